#pragma once
// Reductions over the processes of a run, for the channel programs (a
// serial run's decomposition returns each value as it is). Every process
// must make the same calls; process 0 (the root) writes the files.
namespace channel_example {

template <class Sim>
struct whole_bed {
  const Sim& sim;
  double sum(double x) const { return sim.decomposition().sum(x); }
  double max(double x) const { return sim.decomposition().max(x); }
  bool root() const { return sim.decomposition().rank() == 0; }
};

// Particle-steps counted as the run goes (this process's share; the whole
// bed's work is the sum over the processes), for the throughput.
struct counter {
  double work = 0;
  template <class Sim>
  void operator()(const Sim& s) {
    work += double(s.share_count());
  }
};

}  // namespace channel_example
