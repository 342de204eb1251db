#pragma once
// Reductions over the processes of a distributed run, for the channel
// programs built with MPI (nothing to reduce in a serial one). Every
// process must make the same calls; process 0 (the root) writes the files.
namespace channel_example {

template <class Sim>
struct whole_bed {
  const Sim& sim;
  double sum(double x) const {
    if constexpr (Sim::distributed) return sim.decomposition().sum(x);
    else return x;
  }
  double max(double x) const {
    if constexpr (Sim::distributed) return sim.decomposition().max(x);
    else return x;
  }
  bool root() const {
    if constexpr (Sim::distributed) return sim.decomposition().rank() == 0;
    else return true;
  }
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
