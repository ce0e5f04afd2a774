#pragma once
// The PBF solver's own parameters (the scene's `pbf` section).
#include <string>
#include <vector>

#include "sph/params/param.hpp"
#include "sph/solvers/common_params.hpp"
#include "sph/solvers/iterative_time_step.hpp"

namespace sph {

struct PbfParams {
  Real maxDensityError = 0.1f;  ///< %, the mean compression the constraint iterations stop at
  int minIterations = 2;
  int maxIterations = 100;
  /// epsilon of lambda_i = -C_i / (sum_k |grad_k C_i|^2 + epsilon), as a fraction of that sum at a
  /// particle inside a full lattice (Macklin & Mueller 2013, eq. 11: constraint force mixing)
  Real relaxation = 0.01f;
  /// Artificial pressure s_corr = -k (W(r) / W(delta_q h))^n (Macklin & Mueller 2013, eq. 13),
  /// k as the compression whose correction it adds at r = delta_q h (0: off)
  Real artificialPressure = 0;
  int artificialPressureExponent = 4;      ///< n
  Real artificialPressureDistance = 0.2f;  ///< delta_q, a fraction of the support radius h
  Real xsph = 0.01f;                       ///< c of the XSPH velocity smoothing (Monaghan 1989)
  Real vorticity = 0;                      ///< epsilon of vorticity confinement, m/s (0: off)
  Real viscosity = 1e-6f;                  ///< nu, m^2/s (the Morris et al. 1997 Laplacian)
  IterativeStepParams step = defaultStep();

  /// PBF's own default of the force bound: the position solve is stable at any step, so only
  /// the CFL step and /time/max_dt bound it (README, "Position-based fluids": the resting column measured).
  static IterativeStepParams defaultStep() {
    IterativeStepParams s;
    s.forceFactor = 0.1f;
    return s;
  }

  void describe(ParamVisitor& v) {
    v.real({"max_density_error", "%",
            "the constraint iterations stop once the mean compression max(rho/rho0 - 1, 0) of the "
            "predicted positions is at most this",
            Range::positive(), "", true},
           maxDensityError);
    v.integer({"min_iterations", "", "fewest constraint iterations (position corrections) per step", Range::atLeast(1)},
              minIterations);
    v.integer({"max_iterations", "",
               "most constraint iterations per step (a step that stops there is counted as not "
               "converged); min_iterations = max_iterations: a fixed count",
               Range::atLeast(1)},
              maxIterations);
    v.real({"relaxation", "",
            "epsilon of lambda = -C / (sum |grad C|^2 + epsilon) (Macklin & Mueller 2013, eq. 11), "
            "as a fraction of that sum at a particle inside a full lattice",
            Range::positive(), "", true},
           relaxation);
    v.real({"artificial_pressure", "",
            "k of s_corr = -k (W(r) / W(delta_q h))^n (Macklin & Mueller 2013, eq. 13), as the "
            "compression whose correction it adds at r = delta_q h; 0: off",
            Range::atLeast(0), "", true},
           artificialPressure);
    v.integer({"artificial_pressure_exponent", "", "n of s_corr", Range::closed(1, 16), "", true},
              artificialPressureExponent);
    v.real({"artificial_pressure_distance", "", "delta_q of s_corr, a fraction of the support radius",
            Range::leftOpen(0, 1), "", true},
           artificialPressureDistance);
    v.real({"xsph", "",
            "c of the XSPH velocity smoothing v_i += c sum_j (2 m_j / (rho_i + rho_j)) (v_j - v_i) W_ij "
            "(Monaghan 1989)",
            Range::closed(0, 1), "", true},
           xsph);
    v.real({"vorticity", "m/s",
            "epsilon of vorticity confinement a_i = epsilon (N x omega_i) (Fedkiw et al. 2001; Macklin "
            "& Mueller 2013, eq. 16); 0: off",
            Range::atLeast(0), "", true},
           vorticity);
    v.real({"viscosity", "m²/s", "kinematic viscosity nu (water 1e-6), the Laplacian of Morris, Fox & Zhu (1997)",
            Range::atLeast(0), "", true},
           viscosity);
    step.describe(v);
  }

  std::vector<std::string> crossProblems(const CommonParams& common) const {
    std::vector<std::string> e = step.crossProblems(common.maxTimeStep);
    if (minIterations > maxIterations)
      e.push_back("min_iterations: must be <= max_iterations (" + std::to_string(maxIterations) + "), got " +
                  std::to_string(minIterations));
    return e;
  }
};

}  // namespace sph
