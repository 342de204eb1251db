#pragma once
// Straight-line fits y = slope x + intercept by least squares, and the seed
// paper's robust variant: an initial fit, removal of points whose residual
// exceeds k standard deviations (k = 2), and a final fit of the rest.
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include <graindem/core/error.hpp>

namespace graindem::analyze {

struct line_fit {
  double slope = 0;
  double intercept = 0;
  double slope_error = 0;       // standard error of the slope
  double residual_sd = 0;       // standard deviation of the residuals
  std::size_t points = 0;       // points used
  std::vector<bool> used;       // which of the given points were used
};

inline line_fit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<bool>& use = {}) {
  if (x.size() != y.size())
    throw configuration_error(graindem::message("fit_line: ", x.size(), " x values for ", y.size(), " y values"));
  line_fit f;
  f.used = use.empty() ? std::vector<bool>(x.size(), true) : use;
  std::size_t n = 0;
  for (bool u : f.used) n += u;
  if (n < 2) throw configuration_error(graindem::message("fit_line: ", n, " points cannot define a line"));
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (std::size_t i = 0, k = 0; i < x.size(); ++i)
    if (f.used[i]) {
      a(Eigen::Index(k), 0) = x[i];
      a(Eigen::Index(k), 1) = 1.0;
      b(Eigen::Index(k)) = y[i];
      ++k;
    }
  const Eigen::Vector2d p = a.colPivHouseholderQr().solve(b);
  f.slope = p(0);
  f.intercept = p(1);
  f.points = n;
  const Eigen::VectorXd r = b - a * p;
  f.residual_sd = n > 2 ? std::sqrt(r.squaredNorm() / double(n - 2)) : 0.0;
  const double mean = a.col(0).mean();
  const double sxx = (a.col(0).array() - mean).square().sum();
  f.slope_error = sxx > 0 ? f.residual_sd / std::sqrt(sxx) : 0.0;
  return f;
}

// Fit, drop points more than k residual standard deviations off, fit again.
inline line_fit fit_line_rejecting_outliers(const std::vector<double>& x, const std::vector<double>& y,
                                            double k = 2.0) {
  const line_fit first = fit_line(x, y);
  std::vector<bool> keep(x.size(), true);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    keep[i] = std::fabs(y[i] - (first.slope * x[i] + first.intercept)) <= k * first.residual_sd;
    kept += keep[i];
  }
  if (kept < 2 || kept == x.size()) return first;
  return fit_line(x, y, keep);
}

}  // namespace graindem::analyze
