#pragma once
// Validation helpers shared by the geometry's translation units (not installed).
#include <cmath>
#include <limits>
#include <string>

#include "sph/geometry/geometry_error.hpp"
#include "sph/math/vec.hpp"
#include "sph/params/param.hpp"

namespace sph::geometry_detail {

/// "(1, 2, 3)"
template <int L, class T>
std::string formatPoint(const glm::vec<L, T, glm::defaultp>& p) {
  std::string s = "(";
  for (int k = 0; k < L; ++k) s += (k ? ", " : "") + formatNumber(static_cast<double>(p[k]));
  return s + ")";
}

template <int L, class T>
void requireFinite(const glm::vec<L, T, glm::defaultp>& p, const std::string& key) {
  for (int k = 0; k < L; ++k)
    if (!std::isfinite(p[k])) throw GeometryError(key, "must be finite, got " + formatPoint(p));
}

inline void requirePositive(double v, const std::string& key) {
  if (!(std::isfinite(v) && v > 0)) throw GeometryError(key, "must be finite and > 0, got " + formatNumber(v));
}

/// A finite vector of non-zero length.
template <int L, class T>
void requireDirection(const glm::vec<L, T, glm::defaultp>& p, const std::string& key) {
  requireFinite(p, key);
  if (!(glm::length(glm::vec<L, double, glm::defaultp>(p)) > 0))
    throw GeometryError(key, "must be a non-zero vector, got " + formatPoint(p));
}

/// p / |p|: in T where |p|^2 is a normal finite number of T (glm::normalize, as before), else
/// in double: in float |p|^2 overflows for |p| above about 1e19 and underflows below 1e-19 (a
/// plane normal of [0, 0, 1e20] came out as NaN).
template <int L, class T>
glm::vec<L, T, glm::defaultp> unitDirection(const glm::vec<L, T, glm::defaultp>& p) {
  const T l2 = glm::dot(p, p);
  if (std::isfinite(l2) && l2 >= std::numeric_limits<T>::min()) return glm::normalize(p);
  return glm::vec<L, T, glm::defaultp>(glm::normalize(glm::vec<L, double, glm::defaultp>(p)));
}

}  // namespace sph::geometry_detail
