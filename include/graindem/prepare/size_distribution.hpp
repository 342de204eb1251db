#pragma once
// Particle size distributions for insertion. Each samples a radius from a
// random stream and states the largest radius it can return (the insertion
// grid and the neighbour cutoff need it) and its mean volume (to turn a
// requested volume fraction into a particle count).
//   monodisperse        one radius, the paper's beds
//   discrete_sizes      radii with fractions by number or by mass (LIGGGHTS'
//                       fix particledistribution/discrete uses mass)
//   lognormal_sizes     ln r normal, truncated to [min, max]: regolith-like
#include <cmath>
#include <concepts>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/core/random.hpp>

namespace graindem {

template <class D>
concept size_distribution = requires(const D& d, random_stream& rng) {
  { d.sample(rng) } -> std::convertible_to<double>;
  { d.max_radius() } -> std::convertible_to<double>;
  { d.mean_volume() } -> std::convertible_to<double>;
};

namespace detail {
inline double sphere_volume(double r) { return 4.0 / 3.0 * 3.14159265358979323846 * r * r * r; }
inline void check_radius(double r, const char* what) {
  if (!(r > 0) || !std::isfinite(r))
    throw configuration_error(message(what, " radius ", r, " m must be positive and finite"));
}
}  // namespace detail

struct monodisperse {
  double radius;
  explicit monodisperse(double r) : radius(r) { detail::check_radius(r, "monodisperse"); }
  double sample(random_stream&) const { return radius; }
  double max_radius() const { return radius; }
  double mean_volume() const { return detail::sphere_volume(radius); }
};

enum class fraction_basis { number, mass };

class discrete_sizes {
 public:
  // fractions need not sum to one; they are normalised. With basis mass
  // (equal densities), number fractions are w_k / r_k^3, normalised.
  discrete_sizes(std::vector<double> radii, std::vector<double> fractions, fraction_basis basis = fraction_basis::mass)
      : radii_(std::move(radii)) {
    if (radii_.empty() || radii_.size() != fractions.size())
      throw configuration_error(message("discrete size distribution: ", radii_.size(), " radii and ",
                                                fractions.size(), " fractions (both must be non-empty and equal in number)"));
    double total = 0;
    std::vector<double> number(radii_.size());
    for (std::size_t k = 0; k < radii_.size(); ++k) {
      detail::check_radius(radii_[k], "discrete size distribution:");
      if (!(fractions[k] >= 0) || !std::isfinite(fractions[k]))
        throw configuration_error(message("discrete size distribution: fraction ", fractions[k], " of radius ",
                                                  radii_[k], " m must be non-negative"));
      number[k] = basis == fraction_basis::number ? fractions[k] : fractions[k] / std::pow(radii_[k], 3);
      total += number[k];
    }
    if (!(total > 0)) throw configuration_error(message("discrete size distribution: all fractions are zero"));
    double c = 0;
    for (std::size_t k = 0; k < radii_.size(); ++k) {
      number_.push_back(number[k] / total);
      c += number_.back();
      cumulative_.push_back(c);
    }
    cumulative_.back() = 1.0;
  }
  double sample(random_stream& rng) const {
    const double u = rng.uniform();
    for (std::size_t k = 0; k < cumulative_.size(); ++k)
      if (u < cumulative_[k]) return radii_[k];
    return radii_.back();
  }
  double max_radius() const {
    double r = 0;
    for (std::size_t k = 0; k < radii_.size(); ++k)
      if (number_[k] > 0) r = std::max(r, radii_[k]);
    return r;
  }
  double mean_volume() const {
    double v = 0;
    for (std::size_t k = 0; k < radii_.size(); ++k) v += number_[k] * detail::sphere_volume(radii_[k]);
    return v;
  }
  const std::vector<double>& number_fractions() const { return number_; }

 private:
  std::vector<double> radii_, number_, cumulative_;
};

class lognormal_sizes {
 public:
  // ln r ~ N(ln median, sigma^2), conditioned on min <= r <= max.
  lognormal_sizes(double median, double sigma, double min_radius, double max_radius)
      : median_(median), sigma_(sigma), min_(min_radius), max_(max_radius) {
    detail::check_radius(median, "log-normal median");
    detail::check_radius(min_radius, "log-normal minimum");
    detail::check_radius(max_radius, "log-normal maximum");
    if (!(sigma >= 0) || !std::isfinite(sigma))
      throw configuration_error(message("log-normal sigma ", sigma, " must be non-negative and finite"));
    if (!(min_ <= median_ && median_ <= max_))
      throw configuration_error(message("log-normal bounds [", min_, ", ", max_, "] m must contain the median ",
                                                median_, " m"));
    // mean of r^3 for the truncated distribution, by quadrature in ln r
    const int n = 4000;
    const double a = std::log(min_), b = std::log(max_);
    double num = 0, den = 0;
    for (int k = 0; k <= n; ++k) {
      const double t = a + (b - a) * k / n;
      const double w = (k == 0 || k == n) ? 0.5 : 1.0;
      const double z = sigma_ > 0 ? (t - std::log(median_)) / sigma_ : 0.0;
      const double pdf = std::exp(-0.5 * z * z);
      num += w * pdf * std::exp(3 * t);
      den += w * pdf;
    }
    mean_cube_ = sigma_ > 0 && b > a ? num / den : median_ * median_ * median_;
  }
  double sample(random_stream& rng) const {
    if (sigma_ == 0) return median_;
    for (int attempt = 0; attempt < 100000; ++attempt) {
      const double r = median_ * std::exp(sigma_ * rng.normal());
      if (r >= min_ && r <= max_) return r;
    }
    throw configuration_error(message("log-normal bounds [", min_, ", ", max_,
                                              "] m hold almost none of the distribution"));
  }
  double max_radius() const { return max_; }
  double mean_volume() const { return 4.0 / 3.0 * 3.14159265358979323846 * mean_cube_; }

 private:
  double median_, sigma_, min_, max_, mean_cube_ = 0;
};

}  // namespace graindem
