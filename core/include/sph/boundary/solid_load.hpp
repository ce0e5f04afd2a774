#pragma once
#include <array>

namespace sph {

/// What the fluid exerts on one solid during a step (issue 12): the force, N (per metre of depth
/// in 2D), and its torque about the solid's reference point (SolidWalls::referencePoint), N m.
/// Three components in either dimension; a 2D run fills force x, y and the torque about z.
struct SolidLoad {
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};

}  // namespace sph
