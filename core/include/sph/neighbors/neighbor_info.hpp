#pragma once
#include "sph/math/vec.hpp"

namespace sph {

/// One neighbour j of a particle i, as the seed's NeighborInfo2D: its index, the distance
/// |x_i - x_j|, its square, and the radius vector x_i - x_j.
template <int D>
struct NeighborInfo {
  int particleIndex;
  Real distance;         ///< m
  Real distanceSquared;  ///< m^2
  Vec<D> radiusVector;   ///< x_i - x_j, m
};

using NeighborInfo2D = NeighborInfo<2>;
using NeighborInfo3D = NeighborInfo<3>;

}  // namespace sph
