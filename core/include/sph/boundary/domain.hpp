#pragma once
// The simulation domain: an axis-aligned box, some of whose axes may be periodic. It serves
// the neighbour grid, the periodic wrap and (later) the decomposition over processes; what the
// faces of a non-periodic axis do to the fluid is the wall model's business (wall_model.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "sph/math/vec.hpp"

namespace sph {

template <int D>
struct Domain {
  Vec<D> min{0};                   ///< m, lower corner
  Vec<D> max{1};                   ///< m, upper corner
  std::array<bool, D> periodic{};  ///< per axis: the fluid wraps around instead of meeting walls

  bool anyPeriodic() const {
    for (bool p : periodic)
      if (p) return true;
    return false;
  }
  Real length(int k) const { return max[k] - min[k]; }

  bool contains(const Vec<D>& x) const {
    for (int k = 0; k < D; ++k)
      if (!(x[k] >= min[k] && x[k] <= max[k])) return false;
    return true;
  }

  /// x lies within [min, max] on every walled (non-periodic) axis.
  bool withinWalls(const Vec<D>& x) const {
    for (int k = 0; k < D; ++k)
      if (!periodic[k] && !(x[k] >= min[k] && x[k] <= max[k])) return false;
    return true;
  }
  /// Clamps x into [min, max] on every walled axis (the periodic axes are left alone).
  void clampToWalls(Vec<D>& x) const {
    for (int k = 0; k < D; ++k)
      if (!periodic[k]) x[k] = std::clamp(x[k], min[k], max[k]);
  }

  /// Moves x into [min, max) along periodic axes (the other axes are left alone).
  void wrap(Vec<D>& x) const {
    for (int k = 0; k < D; ++k) {
      if (!periodic[k]) continue;
      const Real lo = min[k], L = max[k] - lo;
      if (x[k] < lo || x[k] >= max[k]) {
        x[k] -= L * std::floor((x[k] - lo) / L);
        if (!(x[k] < max[k])) x[k] = lo;  // rounding of x just below lo
      }
    }
  }

  /// Every problem with the box, "domain.<what>: ..." per line.
  std::vector<std::string> validate() const;
};

extern template struct Domain<2>;
extern template struct Domain<3>;

}  // namespace sph
