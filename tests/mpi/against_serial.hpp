#pragma once
// The owned particles of a distributed run against the same particles of a
// serial run, by id: the largest differences over every process.
#include <algorithm>
#include <cstddef>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

namespace mpi_test {

struct run_difference {
  double position = 0;          // [diameters]
  double velocity = 0;          // of the serial run's largest
  double angular_velocity = 0;  // of the serial run's largest
  double force = 0;             // of the serial run's largest
  double unknown = 0;           // owned particles the serial run does not have
  bool within(double tolerance) const {
    return unknown == 0 && position <= tolerance && velocity <= tolerance && angular_velocity <= tolerance;
  }
};

template <class Serial, class Parallel>
run_difference against_serial(const Serial& serial, const Parallel& parallel) {
  namespace gd = graindem;
  const gd::particles& a = serial.state();
  const gd::particles& b = parallel.state();
  double vmax = 0, wmax = 0, fmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    vmax = std::max(vmax, gd::norm(a.velocity(i)));
    wmax = std::max(wmax, gd::norm(a.angular_velocity(i)));
    fmax = std::max(fmax, gd::norm(a.force(i)));
  }
  const double diameter = 2 * a.max_radius();
  run_difference d;
  for (std::size_t k = 0; k < parallel.owned_count(); ++k) {
    const std::ptrdiff_t i = a.index_of(b.id()[k]);
    if (i < 0) {
      d.unknown += 1;
      continue;
    }
    const std::size_t s = std::size_t(i);
    d.position = std::max(d.position, gd::norm(a.position(s) - b.position(k)) / diameter);
    d.velocity = std::max(d.velocity, gd::norm(a.velocity(s) - b.velocity(k)) / vmax);
    d.angular_velocity = std::max(d.angular_velocity, gd::norm(a.angular_velocity(s) - b.angular_velocity(k)) / wmax);
    d.force = std::max(d.force, gd::norm(a.force(s) - b.force(k)) / fmax);
  }
  const gd::mpi_slabs& dec = parallel.decomposition();
  d.position = dec.max(d.position);
  d.velocity = dec.max(d.velocity);
  d.angular_velocity = dec.max(d.angular_velocity);
  d.force = dec.max(d.force);
  d.unknown = dec.sum(d.unknown);
  return d;
}

}  // namespace mpi_test
