#pragma once
// A contact law's coefficients for every pair of material types, derived
// once from the material table by the law's slots (each its own: see
// contact/slot.hpp), and their SIMD lane form: the same for every lane when
// the bed has one type, one pair of types per lane otherwise. The fields are
// the slots' own, visited through each_coefficient, so a slot with a new
// coefficient needs no change here, in the force loops or in the checkpoint.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <graindem/contact/contact_law.hpp>
#include <graindem/core/aligned_vector.hpp>
#include <graindem/core/error.hpp>
#include <graindem/material/material_table.hpp>

namespace graindem {

template <contact_law_type Law>
class law_coefficients {
 public:
  using value_type = typename Law::template coefficients<double>;

  law_coefficients() = default;
  law_coefficients(const Law& law, const material_table& m) { rebuild(law, m); }

  // Derives every pair's coefficients again (after the table or the law's
  // parameters changed).
  void rebuild(const Law& law, const material_table& m) {
    n_ = m.type_count();
    k_.clear();
    k_.reserve(std::size_t(n_) * std::size_t(n_));
    for (int i = 1; i <= n_; ++i)
      for (int j = 1; j <= n_; ++j) k_.push_back(law.derive(m, i, j));
  }

  int type_count() const { return n_; }
  // Unchecked: the force loops call this per contact.
  const value_type& operator()(int ti, int tj) const {
    return k_[std::size_t(ti - 1) * std::size_t(n_) + std::size_t(tj - 1)];
  }

 private:
  int n_ = 0;
  std::vector<value_type> k_;
};

// A coefficient table as a checkpoint holds it: the fields' names
// ("slot.field") and every pair's values, pair (1, 1), (1, 2), ... in turn.
struct saved_coefficients {
  int type_count = 0;
  std::vector<std::string> names;
  std::vector<double> values;
};

template <contact_law_type Law>
std::vector<std::string> coefficient_names() {
  std::vector<std::string> n;
  typename Law::template coefficients<double> k{};
  Law::each_coefficient([&](const char* slot, const char* field, double&) { n.push_back(std::string(slot) + "." + field); },
                        k);
  return n;
}

template <contact_law_type Law>
saved_coefficients save_coefficients(const law_coefficients<Law>& t) {
  saved_coefficients s{t.type_count(), coefficient_names<Law>(), {}};
  for (int i = 1; i <= t.type_count(); ++i)
    for (int j = 1; j <= t.type_count(); ++j)
      Law::each_coefficient([&](const char*, const char*, const double& v) { s.values.push_back(v); }, t(i, j));
  return s;
}

// Refuses, naming the field, the types and both values, a table that is not
// the one `t` holds (a checkpoint's against the loading simulation's law).
template <contact_law_type Law>
void check_same_coefficients(const saved_coefficients& file, const law_coefficients<Law>& t, const std::string& source) {
  const saved_coefficients mine = save_coefficients(t);
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (file.names != mine.names)
    throw io_error(message(source, ": written by a contact law with the coefficients (", list(file.names),
                                   "); this simulation's law has (", list(mine.names), ")"));
  if (file.type_count != mine.type_count || file.values.size() != mine.values.size())
    throw io_error(message(source, ": its coefficient table covers ", file.type_count,
                                   " material types, this simulation's ", mine.type_count));
  const std::size_t f = mine.names.size();
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (std::size_t k = 0; k < mine.values.size(); ++k)
    if (!same(file.values[k], mine.values[k]))
      throw io_error(message(source, ": its run used ", mine.names[k % f], " = ", file.values[k],
                                     " for types ", k / f / std::size_t(file.type_count) + 1, " and ",
                                     k / f % std::size_t(file.type_count) + 1, "; this simulation's law derives ",
                                     mine.values[k], " from the same materials: give the law the file's parameters "
                                     "to continue the run exactly"));
}

namespace detail {

template <contact_law_type Law, class B>
typename Law::template coefficients<B> broadcast_coefficients(const typename Law::template coefficients<double>& k) {
  typename Law::template coefficients<B> out;
  Law::each_coefficient([](const char*, const char*, B& o, const double& v) { o = B(v); }, out, k);
  return out;
}

template <contact_law_type Law, class B, std::size_t... L>
void gather_lanes(typename Law::template coefficients<B>& out,
                  const std::array<const typename Law::template coefficients<double>*, B::size>& lane,
                  std::index_sequence<L...>) {
  Law::each_coefficient(
      [](const char*, const char*, B& o, const auto&... v) {
        alignas(storage_alignment) const double values[B::size] = {v...};
        o = B::load_aligned(values);
      },
      out, *lane[L]...);
}

// coefficients_of(l) gives the scalar coefficients of lane l.
template <contact_law_type Law, class B, class PerLane>
typename Law::template coefficients<B> gather_coefficients(PerLane&& coefficients_of) {
  std::array<const typename Law::template coefficients<double>*, B::size> lane;
  for (std::size_t l = 0; l < B::size; ++l) lane[l] = &coefficients_of(l);
  typename Law::template coefficients<B> out;
  gather_lanes<Law, B>(out, lane, std::make_index_sequence<B::size>{});
  return out;
}

}  // namespace detail
}  // namespace graindem
