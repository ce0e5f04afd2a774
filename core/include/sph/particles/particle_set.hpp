#pragma once
// Structure-of-arrays particle storage.
//
// Every per-particle array is listed exactly once, in `forEachField`; resize, add, remove,
// reorder and IO all go through that visitor, so a new field is added in one place.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "sph/math/vec.hpp"

namespace sph {

using ParticleId = std::uint64_t;

/// Initial state of one particle, used by `ParticleSet::add`.
template <int D>
struct ParticleInit {
  Vec<D> position{};   ///< m
  Vec<D> velocity{};   ///< m/s
  Real mass = 0;       ///< kg (2D: kg per metre of depth)
  Real density = 0;    ///< kg/m^3, overwritten by the first density pass
};

template <int D>
class ParticleSet {
 public:
  std::vector<Vec<D>> position;      ///< m
  std::vector<Vec<D>> velocity;      ///< m/s
  std::vector<Vec<D>> acceleration;  ///< m/s^2
  std::vector<Real> density;         ///< kg/m^3
  std::vector<Real> pressure;        ///< Pa
  std::vector<Real> mass;            ///< kg
  std::vector<ParticleId> id;        ///< stable across add, remove and reordering

  /// Calls f(name, vector&) for every per-particle array, in a fixed order.
  template <class F>
  void forEachField(F&& f) {
    f("position", position);
    f("velocity", velocity);
    f("acceleration", acceleration);
    f("density", density);
    f("pressure", pressure);
    f("mass", mass);
    f("id", id);
  }
  template <class F>
  void forEachField(F&& f) const {
    const_cast<ParticleSet*>(this)->forEachField([&](const char* name, auto& v) { f(name, std::as_const(v)); });
  }

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }

  /// Next id `add` hands out; ids are never reused.
  ParticleId nextId() const { return nextId_; }

  void reserve(std::size_t n) {
    forEachField([&](const char*, auto& v) { v.reserve(n); });
  }

  /// Appends one particle; returns its stable id.
  ParticleId add(const ParticleInit<D>& p) {
    const std::size_t n = size();
    forEachField([&](const char*, auto& v) { v.resize(n + 1); });
    position[n] = p.position;
    velocity[n] = p.velocity;
    acceleration[n] = Vec<D>(0);
    density[n] = p.density;
    pressure[n] = 0;
    mass[n] = p.mass;
    id[n] = nextId_++;
    return id[n];
  }

  /// Removes every particle i with pred(i) true. The others keep their relative order.
  /// Returns how many were removed.
  template <class Pred>
  std::size_t removeIf(Pred&& pred) {
    const std::size_t n = size();
    std::vector<std::uint8_t> drop(n);
    std::size_t dropped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      drop[i] = pred(i) ? 1 : 0;
      dropped += drop[i];
    }
    if (dropped == 0) return 0;
    forEachField([&](const char*, auto& v) {
      std::size_t w = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (!drop[i]) v[w++] = v[i];
      v.resize(w);
    });
    return dropped;
  }

  /// Removes the particles with the given indices (any order, duplicates allowed).
  std::size_t removeIndices(std::span<const std::size_t> indices) {
    std::vector<std::uint8_t> drop(size());
    for (std::size_t i : indices) {
      if (i >= size()) throw std::out_of_range("ParticleSet::removeIndices: index out of range");
      drop[i] = 1;
    }
    return removeIf([&](std::size_t i) { return drop[i] != 0; });
  }

  /// Applies a permutation: new index k holds what was at order[k]. `order` must be a
  /// permutation of [0, size()).
  void reorder(std::span<const std::uint32_t> order) {
    forEachField([&](const char*, auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      static_assert(std::is_trivially_copyable_v<T>);
      // one reusable scratch buffer: no allocation once it has grown
      scratch_.resize((v.size() * sizeof(T) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t));
      T* tmp = reinterpret_cast<T*>(scratch_.data());
      for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
      std::memcpy(v.data(), tmp, v.size() * sizeof(T));
    });
  }

  /// True when every array has the same length and ids are unique and below nextId().
  bool consistent() const {
    bool ok = true;
    forEachField([&](const char*, const auto& v) { ok = ok && v.size() == size(); });
    if (!ok) return false;
    std::vector<ParticleId> ids = id;
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) return false;
    return ids.empty() || ids.back() < nextId_;
  }

  /// Index of the particle with this id, or size() if none (linear search).
  std::size_t indexOf(ParticleId pid) const {
    return static_cast<std::size_t>(std::find(id.begin(), id.end(), pid) - id.begin());
  }

  /// For checkpoints: restores the id counter.
  void setNextId(ParticleId next) { nextId_ = next; }

 private:
  ParticleId nextId_ = 0;
  std::vector<std::max_align_t> scratch_;  // reorder's buffer, reused
};

}  // namespace sph
