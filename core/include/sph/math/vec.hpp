#pragma once
// Scalar and vector types shared by the whole library.
//
// One code path for 2D and 3D: every dimension-dependent type is `Vec<D>`, a glm vector of
// `Real`. The dimension is chosen once, where a scene is built.
#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

// The SSE2 code paths that must give the scalar code's bits (the neighbour filter, DFSPH's
// density pass): only where the compiler cannot contract the scalar code's a * b + c into a
// fused multiply-add, which rounds once. With FMA in the target (SPH_NATIVE on a machine that
// has it) the scalar code runs everywhere, so that the paths still agree.
#if defined(__SSE2__) && !defined(__FMA__) && !defined(__FMA4__)
#define SPH_SSE2_EXACT 1
#endif

namespace sph {

#ifdef SPH_USE_DOUBLE
using Real = double;
#else
using Real = float;  ///< all particle data is stored in this type
#endif

template <int D>
using Vec = glm::vec<D, Real, glm::defaultp>;

template <int D>
using IVec = glm::vec<D, int, glm::defaultp>;

inline constexpr Real kPi = std::numbers::pi_v<Real>;

template <int D>
concept SupportedDim = (D == 2 || D == 3);

template <int D>
inline Real dot(const Vec<D>& a, const Vec<D>& b) {
  return glm::dot(a, b);
}

template <int D>
inline Real lengthSquared(const Vec<D>& a) {
  return glm::dot(a, a);
}

template <int D>
inline bool isFinite(const Vec<D>& a) {
  for (int k = 0; k < D; ++k)
    if (!std::isfinite(a[k])) return false;
  return true;
}

/// spacing^D: the volume (area in 2D) one lattice particle stands for.
template <int D>
inline Real cellVolume(Real spacing) {
  if constexpr (D == 2)
    return spacing * spacing;
  else
    return spacing * spacing * spacing;
}

}  // namespace sph
