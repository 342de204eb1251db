#pragma once
// Reductions over the processes of a run, for the channel programs (a
// serial run's decomposition returns each value as it is). Every process
// must make the same calls; process 0 (the root) writes the files.
#include <cstddef>
#include <vector>

#include <graindem/storage/particles.hpp>

namespace channel_example {

template <class Sim>
struct whole_bed {
  const Sim& sim;
  double sum(double x) const { return sim.decomposition().sum(x); }
  double max(double x) const { return sim.decomposition().max(x); }
  bool root() const { return sim.decomposition().rank() == 0; }
  // A serial run: its particles are the whole bed.
  bool holds_whole_bed() const { return sim.decomposition().size() == 1 && sim.share_count() == sim.state().size(); }
  // The whole bed on the root: a serial run's own particles, or `gathered`
  // filled by gather(); null elsewhere.
  const graindem::particles* bed(graindem::particles& gathered) const {
    if (holds_whole_bed()) return &sim.state();
    std::vector<double> none;
    return gather(gathered, {}, none) ? &gathered : nullptr;
  }

  // The whole bed's particles on the root, in process order (a serial
  // run's own, copied; bed() gives them without a copy), and with them the
  // values `extra` holds for this process's share (as many for each
  // particle) into `all_extra`; true on the root.
  bool gather(graindem::particles& all, const std::vector<double>& extra, std::vector<double>& all_extra) const {
    const graindem::particles& p = sim.state();
    const std::size_t n = sim.share_count(), rec = p.record_size();
    if (holds_whole_bed()) {
      // a serial run's bed is its particles: one copy, not the records
      // packed, gathered and unpacked (three copies of a paper-scale bed)
      all = p;
      all_extra = extra;
      return true;
    }
    std::vector<double> mine(n * rec);
    for (std::size_t i = 0; i < n; ++i) p.pack(i, mine.data() + i * rec);
    const std::vector<double> records = sim.decomposition().gather(mine);
    all_extra = sim.decomposition().gather(extra);
    if (!root()) return false;
    all = p;
    all.truncate(0);
    all.reserve(records.size() / rec);
    for (std::size_t k = 0; k < records.size(); k += rec) all.append_packed(&records[k]);
    return true;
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
