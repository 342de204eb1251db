#pragma once
// The grain line of the authors' MATLAB and the sensor rows counted down
// from it (efrizz-umd/SID_runout matlab_code/harvest/Production/):
//   grain line   findGrainLineEvery.m l.71-156: 1 cm x 1 cm cells over x in
//                [0, 2 cm] and y in [0, max y]; per cell the largest z + r of
//                the particles whose centre lies in it (a centre belongs to
//                the cell whose lower bound is the last one strictly below
//                it); the mean over every cell, an empty cell counting 0
//   rows         HarvestNoPlot_Production.m l.47-125: N_z = floor(grain line
//                / bin) whole bins from grain line - N_z bin up to the grain
//                line, the partial bin at the floor dropped
// Their x runs from the lowest particle centre (they shift x by |min x| in a
// box centred on x = 0); here x is measured from the lowest centre, which is
// that box's shift and the same cells in graindem's [0, w) box.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <charconv>
#include <string>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/core/error.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::analyze {

struct grain_line_spec {
  double width = 0.02;  // [m] the periodic x extent the cells cover
  double cell = 0.01;   // [m] the cells' side in x and y
};

namespace grain_line_detail {

// The number of bounds 0, cell, 2 cell, ... strictly below v (the cell's
// 1-based index as their MATLAB counts it; 0 below the first bound).
inline std::size_t bounds_below(double v, double cell) {
  if (!(v > 0)) return 0;
  const double f = v / cell;
  const auto k = std::size_t(std::floor(f));
  return f == double(k) ? k : k + 1;
}


// The cells' highest z + r over particles [0, n), x measured from xmin and
// y cut at ymax as their MATLAB does; nx * ny values, row y, empty cells 0.
inline std::vector<double> cell_tops(const particles& p, std::size_t n, double xmin, std::size_t nx,
                                     std::size_t ny, double cell) {
  std::vector<double> top(nx * ny, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const vec3d x = p.position(i);
    const std::size_t cx = bounds_below(x.x - xmin, cell);
    const std::size_t cy = bounds_below(x.y, cell);
    if (cx < 1 || cx > nx || cy < 1 || cy > ny) continue;
    double& h = top[(cy - 1) * nx + (cx - 1)];
    h = std::max(h, x.z + p.radius(i));
  }
  return top;
}

inline void check(const grain_line_spec& g) {
  if (!(g.width > 0) || !(g.cell > 0))
    throw configuration_error(graindem::message("grain line: cells of ", g.cell, " m over a width of ",
                                                        g.width, " m"));
}

// The cells of the bounds 0:cell:w and 0:cell:ymax, as MATLAB's colon makes them.
inline std::size_t cells_to(double extent, double cell) {
  return extent > 0 ? std::size_t(std::floor(extent / cell * (1 + 1e-12))) : 0;
}

// The lowest centre's x and the highest centre's y of particles [0, n): the
// origin of their MATLAB's x cells and the end of their y cells.
struct cell_origin {
  double xmin = HUGE_VAL, ymax = -HUGE_VAL;
};
inline cell_origin origin_of(const particles& p, std::size_t n) {
  cell_origin o;
  for (std::size_t i = 0; i < n; ++i) {
    o.xmin = std::min(o.xmin, p.position(i).x);
    o.ymax = std::max(o.ymax, p.position(i).y);
  }
  return o;
}

inline double mean(const std::vector<double>& cells) {
  double s = 0;
  for (double h : cells) s += h;
  return cells.empty() ? 0.0 : s / double(cells.size());
}

}  // namespace grain_line_detail

// The grain line [m] of particles (a frame of a run).
inline double grain_line(const particles& p, grain_line_spec g = {}) {
  grain_line_detail::check(g);
  const auto o = grain_line_detail::origin_of(p, p.size());
  const std::size_t nx = grain_line_detail::cells_to(g.width, g.cell), ny = grain_line_detail::cells_to(o.ymax, g.cell);
  if (nx == 0 || ny == 0) return 0.0;
  return grain_line_detail::mean(grain_line_detail::cell_tops(p, p.size(), o.xmin, nx, ny, g.cell));
}

// The grain line [m] of a simulation's whole bed (collective when
// distributed: every process gets the whole bed's value).
template <class Sim>
double grain_line_of(const Sim& sim, grain_line_spec g = {}) {
  grain_line_detail::check(g);
  const particles& p = sim.state();
  const std::size_t n = sim.share_count();
  auto [xmin, ymax] = grain_line_detail::origin_of(p, n);
  xmin = -sim.decomposition().max(-xmin);
  ymax = sim.decomposition().max(ymax);
  const std::size_t nx = grain_line_detail::cells_to(g.width, g.cell), ny = grain_line_detail::cells_to(ymax, g.cell);
  if (nx == 0 || ny == 0) return 0.0;
  // each process's cell maxima, the largest of each cell kept
  const std::vector<double> all =
      sim.decomposition().allgather(grain_line_detail::cell_tops(p, n, xmin, nx, ny, g.cell));
  std::vector<double> cell(nx * ny, 0.0);
  for (std::size_t k = 0; k < all.size(); ++k) cell[k % cell.size()] = std::max(cell[k % cell.size()], all[k]);
  return grain_line_detail::mean(cell);
}

// The lower edge of the lowest whole bin below the grain line: rows counted
// down from it in bins of `bin`, the partial bin at the floor dropped.
inline double rows_from_grain_line(double grain_line, double bin) {
  if (!(bin > 0) || !(grain_line >= bin))
    throw configuration_error(graindem::message("grain line ", grain_line, " m holds no whole bin of ", bin,
                                                        " m"));
  return grain_line - std::floor(grain_line / bin) * bin;
}

// A sensor record's rows counted down from the grain line `line` (the whole
// bins below it) and the line kept in its meta, where a reader of the
// record finds which rows it holds.
inline void bin_from_grain_line(record_layout& l, double line) {
  l.grid.z_lo = rows_from_grain_line(line, l.grid.bin);
  l.grid.z_hi = line;
  char b[32];  // the shortest text that reads back as the same double
  const auto r = std::to_chars(b, b + sizeof b, line);
  l.meta += "bins_from grain_line " + std::string(b, r.ptr) + "\n";
}

}  // namespace graindem::analyze
