#pragma once
// The pair terms of the momentum equation that several solvers share: the physical viscosity
// (Morris, Fox & Zhu 1997), Monaghan's artificial viscosity and the symmetric pressure gradient.
// A solver's force pass calls them per neighbour pair, so the separate and the fused stages (and
// every solver that reuses them) give bitwise the same accelerations.
#include "sph/math/vec.hpp"

namespace sph {

template <int D>
struct PairForces {
  Real h, h2, nu, eta2, alpha, beta, eps, cbar;
  /// alpha > 0 or beta > 0: the artificial term is evaluated. Without it (DFSPH, PBF, a WCSPH scene
  /// with alpha = beta = 0) the term is an exact zero, skipped: the pair's cost is the Morris
  /// term's, with no unpredictable branch on approaching pairs (the sums are the same but for
  /// the sign of a component that is exactly 0).
  bool artificial;

  /// h the support radius, nu the kinematic viscosity, alpha/beta/eps the artificial viscosity
  /// (alpha = 0: none), cbar the speed of sound it scales with.
  static PairForces make(Real h, Real nu, Real alpha, Real beta, Real eps, Real cbar) {
    return {h, h * h, nu, Real(0.01) * (h / 2) * (h / 2), alpha, beta, eps, cbar, alpha > 0 || beta > 0};
  }

  /// Viscous acceleration on i from j (or a ghost) of mass mj, density rhoj, velocity vj, at
  /// radius vector r = x_i - x_j (|r|^2 = dist2 > 0), with gradW = grad W(r).
  /// invRhoi, invRhoj: 1/rho; rg = r.gradW (= |r| dW/dr).
  Vec<D> viscosity(const Vec<D>& vi, Real rhoi, Real invRhoi, Real mj, Real rhoj, Real invRhoj, const Vec<D>& r,
                   Real dist2, const Vec<D>& vj, const Vec<D>& gradW, Real rg) const {
    const Vec<D> vij = vi - vj;
    const Real vr = dot<D>(vij, r);
    // Physical viscosity, the SPH Laplacian of Morris, Fox & Zhu (1997, eq. 8) with mu = rho nu:
    //   nu lap(v)_i = sum_j m_j nu (rho_i + rho_j)/(rho_i rho_j) (r_ij.gradW_ij)/(r^2 + 0.01 hs^2) v_ij,
    // hs = h/2 the smoothing length. Symmetric in i and j, so linear momentum is conserved. It
    // replaces the seed's garbled eq. 7, keeping its intent. (The other common form, 2(d+2) nu
    // sum_j m_j/rho_j (v_ij.r_ij)/(r^2 + eta^2) gradW_ij (Monaghan 2005, sec. 6.2), is exact only
    // for a well-sampled kernel: with the 8 neighbours of a 2D lattice at h = 2 dx it rests on the
    // 4 diagonal ones alone and gives 0.65 nu; this form gives 1.002 nu. Measured with a decaying
    // shear wave, see validation/findings.md.)
    Vec<D> acc = morris(vij, invRhoi, mj, invRhoj, dist2, rg);
    // Monaghan (1992) artificial viscosity, seed eq. 11, only for approaching particles:
    // -m_j Pi_ij gradW with Pi_ij = (-alpha cbar mu + beta mu^2) / rhoBar, mu = h v.r / (r^2 + eps h^2).
    if (artificial && vr < 0) {
      const Real mu = h * vr / (dist2 + eps * h2);
      const Real mOverRhoBar = Real(2) * mj / (rhoi + rhoj);
      acc += (mOverRhoBar * mu * (alpha * cbar - beta * mu)) * gradW;
    }
    return acc;
  }

  /// The physical term of viscosity() alone, for the relative velocity vij = v_i - v_j (a solver
  /// without artificial viscosity that has r.gradW at hand).
  Vec<D> morris(const Vec<D>& vij, Real invRhoi, Real mj, Real invRhoj, Real dist2, Real rg) const {
    // (rho_i + rho_j)/(rho_i rho_j) = 1/rho_i + 1/rho_j: no division but the one below
    return (mj * nu * (invRhoi + invRhoj) * rg / (dist2 + eta2)) * vij;
  }

  /// Pressure acceleration on i from j: symmetric gradient, seed eq. 6 (Monaghan 1992),
  /// -m_j (P_i/rho_i^2 + P_j/rho_j^2) grad W_ij; conserves linear momentum.
  Vec<D> pressure(Real pOverRho2i, Real mj, Real pOverRho2j, const Vec<D>& gradW) const {
    return -(mj * (pOverRho2i + pOverRho2j)) * gradW;
  }
};

}  // namespace sph
