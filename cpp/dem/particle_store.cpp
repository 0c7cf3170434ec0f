#include "dem/particle_store.hpp"

#include <algorithm>

namespace afloc::dem {

void PrimaryStore::resize(Index n) {
  const auto m = static_cast<std::size_t>(n);
  const std::size_t old = radius_m.size();
  for_each_real_array([m](std::vector<Real>& v) { v.resize(m, Real(0)); });
  if (m > old) std::fill(porosity.begin() + static_cast<std::ptrdiff_t>(old), porosity.end(), Real(1));
  wall_touching.resize(m, 0);
  body.resize(m, kNone);
  next.resize(m, kNone);
  id.resize(m, kNone);
  for (std::size_t k = old; k < m; ++k) id[k] = static_cast<Index>(k);  // created in index order
}

void BodyStore::resize(Index n) {
  const auto m = static_cast<std::size_t>(n);
  const std::size_t old = mass_kg.size();
  for_each_real_array([m](std::vector<Real>& v) { v.resize(m, Real(0)); });
  if (m > old) std::fill(cos_theta.begin() + static_cast<std::ptrdiff_t>(old), cos_theta.end(), Real(1));
  first.resize(m, kNone);
  count.resize(m, 0);
  fine_step.resize(m, appended_fine_step);
  ++generation_;
}

void BodyStore::set_mass_properties(Index b, Real mass, Real inertia) {
  const auto k = static_cast<std::size_t>(b);
  mass_kg[k] = mass;
  inertia_kg_m2[k] = inertia;
  inverse_mass_1_per_kg[k] = 1 / mass;
  inverse_inertia_1_per_kg_m2[k] = 1 / inertia;
}

Index BodyStore::append() {
  const Index b = size();
  resize(b + 1);
  return b;
}

Index BodyStore::swap_remove(Index b) {
  const Index last = size() - 1;
  auto move_last = [&](auto& v) {
    v[static_cast<std::size_t>(b)] = v[static_cast<std::size_t>(last)];
    v.pop_back();
  };
  for_each_real_array(move_last);
  move_last(first);
  move_last(count);
  move_last(fine_step);
  ++generation_;
  return b == last ? kNone : last;
}

std::vector<Index> index_by_id(const PrimaryStore& p) {
  std::vector<Index> index(p.id.size(), kNone);
  for (std::size_t i = 0; i < p.id.size(); ++i) index[static_cast<std::size_t>(p.id[i])] = static_cast<Index>(i);
  return index;
}

std::vector<Index> body_labels(const PrimaryStore& p, const BodyStore& b) {
  std::vector<Index> label(static_cast<std::size_t>(b.size()), kNone);
  for (Index k = 0; k < b.size(); ++k) {
    Index smallest = kNone;
    for (Index i = b.first[k]; i != kNone; i = p.next[i]) {
      if (smallest == kNone || p.id[i] < smallest) smallest = p.id[i];
    }
    label[static_cast<std::size_t>(k)] = smallest;
  }
  return label;
}

}  // namespace afloc::dem
