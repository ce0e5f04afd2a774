#pragma once
// The WCSPH solver's own parameters (the scene's `wcsph` section); what every solver shares is
// in CommonParams.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sph/params/param.hpp"

namespace sph {

enum class EquationOfState {
  Linear,  ///< P = k (rho - rho0)                      (seed eq. 4)
  Tait,    ///< P = B ((rho/rho0)^gamma - 1), B = rho0 k / gamma   (Monaghan 1994; Becker & Teschner 2007)
};

/// How particles get their density.
enum class DensityMethod {
  Summation,   ///< rho_i = sum_j m_j W_ij every step (seed eq. 3)
  Continuity,  ///< d rho_i/dt = sum_j m_j (v_i - v_j).grad W_ij, integrated (Monaghan 1992),
               ///< optionally with the delta-SPH diffusion term (densityDiffusion)
};

/// Particle shifting: a position correction after each move that spreads the particles towards
/// a uniform distribution.
enum class ShiftingMethod {
  None,
  Lind,  ///< Fickian shifting, dr_i = -D grad C_i, D = A hs |v_i| dt (Lind, Xu, Stansby & Rogers
         ///< 2012, J. Comput. Phys. 231, section 3), its normal part removed at the free surface
};

/// The speed U in the shifting diffusivity D = A hs U dt.
enum class ShiftingVelocity {
  Particle,  ///< U = |v_i|, the particle's own speed (Lind et al. 2012)
  Max,       ///< U = max_j |v_j|, the flow's largest speed in this step, the same for every particle:
             ///< the velocity scale of the delta-plus-SPH shifting (Sun, Colagrossi, Marrone & Zhang
             ///< 2017, CMAME 315, whose coefficient CFL Ma (2h)^2 is a flow-wide Mach number), so that
             ///< particles near stagnation points, where a lattice stretches, are shifted too
};

inline constexpr Choice kEquationOfStateChoices[] = {{"linear", static_cast<int>(EquationOfState::Linear)},
                                                     {"tait", static_cast<int>(EquationOfState::Tait)}};
inline constexpr Choice kDensityMethodChoices[] = {{"summation", static_cast<int>(DensityMethod::Summation)},
                                                   {"continuity", static_cast<int>(DensityMethod::Continuity)}};
inline constexpr Choice kShiftingChoices[] = {{"none", static_cast<int>(ShiftingMethod::None)},
                                              {"lind", static_cast<int>(ShiftingMethod::Lind)}};
inline constexpr Choice kShiftingVelocityChoices[] = {{"particle", static_cast<int>(ShiftingVelocity::Particle)},
                                                      {"max", static_cast<int>(ShiftingVelocity::Max)}};

/// In both equations of state the stiffness k = c0^2 is the slope dP/drho at rest density, so
/// c0 = sqrt(k) is the numerical speed of sound.
///
/// Two sets of defaults: the members' (WcsphParams{}) are the specification's method, density
/// summation without diffusion or shifting, which the stage tests build on; a scene that does not
/// say gets sceneDefaults(), the configuration the validation cases measured best
/// (docs/validation/report.md, "Configurations").
struct WcsphParams {
  EquationOfState equationOfState = EquationOfState::Linear;
  Real stiffness = 0;                 ///< k, m^2/s^2 (= c0^2). 0: chosen at initialize() so that
                                      ///< c0 = 10 sqrt(2 |g| H), H the fluid's height (Mach ~0.1, ~1 % compression),
                                      ///< or 10 sqrt(v^2 + 2 |g| f) for an emitter (SolverSetup::sourceSpeed)
  Real taitExponent = 7;              ///< gamma, for the Tait equation
  Real viscosity = 1e-6;              ///< nu, m^2/s, kinematic viscosity (water: 1e-6)
  Real alpha = 0.02;                  ///< Monaghan artificial viscosity, linear coefficient (seed eq. 11)
  Real beta = 0;                      ///< Monaghan artificial viscosity, quadratic coefficient
  Real epsilon = 0.01;                ///< eps in mu_ij's denominator |r|^2 + eps h^2
  bool clampNegativePressure = true;  ///< P = max(P, 0): no tension at free surfaces
  DensityMethod density = DensityMethod::Summation;
  Real densityDiffusion = 0;    ///< delta of the delta-SPH term (0.1 is usual; continuity only)
  Real backgroundPressure = 0;  ///< p_b, Pa, added to the equation of state (keeps P > 0 where
                                ///< the flow has suction: against the tensile instability)
  bool fuseForceStages = true;  ///< run viscosity and pressure in one neighbour pass (same result)
  ShiftingMethod shifting = ShiftingMethod::None;
  Real shiftingCoefficient = 2;                                    ///< A in D = A hs U dt (Lind et al. 2012 use 2)
  ShiftingVelocity shiftingVelocity = ShiftingVelocity::Particle;  ///< U in D
  Real shiftingSurfaceThreshold = 0.9f;                            ///< free surface where div r_i < this x dimension

  void describe(ParamVisitor& v) {
    v.enumeration(
        {"equation_of_state", "", "P = k (rho - rho0), or Tait P = B ((rho/rho0)^gamma - 1), B = rho0 k / gamma"},
        equationOfState, kEquationOfStateChoices);
    v.real({"stiffness", "m²/s²",
            "k = c0²; 0: automatic, c0 = max(10 sqrt(2 |g| H), 10 max|v|), H the fluid's height; emitters count with "
            "sqrt(v² + 2 |g| f), f the nozzle's height above the floor",
            Range::atLeast(0), "", true, "(0: automatic)"},
           stiffness);
    v.real({"tait_exponent", "", "gamma of the Tait equation", Range::atLeast(1)}, taitExponent);
    v.real({"viscosity", "m²/s", "kinematic viscosity nu (water 1e-6), the Laplacian of Morris, Fox & Zhu (1997)",
            Range::atLeast(0), "", true},
           viscosity);
    v.real({"alpha", "", "Monaghan (1992) artificial viscosity, linear term", Range::atLeast(0), "", true}, alpha);
    v.real({"beta", "", "Monaghan artificial viscosity, quadratic term", Range::atLeast(0), "", true}, beta);
    v.real({"epsilon", "", "eps in |r|² + eps h² of the artificial viscosity", Range::positive()}, epsilon);
    v.boolean({"clamp_negative_pressure", "", "P = max(P, 0): no tension at free surfaces"}, clampNegativePressure);
    v.enumeration({"density", "",
                   "summation: rho_i = sum_j m_j W_ij every step (seed eq. 3); continuity: d rho/dt = "
                   "sum_j m_j v_ij . grad W_ij integrated with the new velocities"},
                  density, kDensityMethodChoices);
    v.real({"density_diffusion", "",
            "delta of the delta-SPH term (Molteni & Colagrossi 2009, Antuono et al. 2010), its "
            "hydrostatic part subtracted; 0.1 is usual; needs density continuity",
            Range::atLeast(0)},
           densityDiffusion);
    v.real({"background_pressure", "Pa", "p_b added to the equation of state (against the tensile instability)",
            Range::atLeast(0)},
           backgroundPressure);
    v.boolean(
        {"fuse_force_stages", "", "viscosity and pressure in one neighbour pass (bitwise the same result, faster)"},
        fuseForceStages);
    v.enumeration({"shifting", "",
                   "particle shifting after each move: none, or lind: dr_i = -A hs U dt grad C_i, C the "
                   "particle concentration (Lind et al. 2012), tangential only at the free surface"},
                  shifting, kShiftingChoices);
    // (at most 100: dam_break_2d with shifting ran to 0.6 s at A = 256 and came apart at 512, its
    // particles piled onto one another at a density 1e19 x rho0; validation uses 1-16)
    v.real({"shifting_coefficient", "", "A in the shifting diffusivity D = A hs U dt (Lind et al. 2012: 2)",
            Range::leftOpen(0, 100), "", true},
           shiftingCoefficient);
    v.enumeration({"shifting_velocity", "",
                   "U in the shifting diffusivity: particle, the particle's own speed |v_i| (Lind et al. 2012); "
                   "max, the largest fluid speed of the step, for every particle (the flow-wide velocity scale of "
                   "Sun et al. 2017's delta-plus-SPH: particles at stagnation points are shifted too)"},
                  shiftingVelocity, kShiftingVelocityChoices);
    v.real({"shifting_surface_threshold", "",
            "a particle with div r_i < this x dimension is on the free surface and keeps only the part of its "
            "shift along the surface (0.9: 1.8 in 2D, 2.7 in 3D; on a lattice of the cubic spline at h = 2 dx "
            "a flat surface row has 1.48 / 2.49, the interior 2.02 / 3.06)",
            Range::closed(0, 1), "", true},
           shiftingSurfaceThreshold);
  }

  /// What a scene gets for the keys it does not give: the continuity density with delta-SPH
  /// diffusion (0.1) and shifting with the flow-wide velocity scale (A = 4). Measured against every
  /// validation case with the specification's method, delta-SPH alone and summation with
  /// shifting (scripts/validate-configurations.sh, docs/validation/report.md).
  static WcsphParams sceneDefaults() {
    WcsphParams p;
    p.density = DensityMethod::Continuity;
    p.densityDiffusion = 0.1f;
    p.shifting = ShiftingMethod::Lind;
    p.shiftingVelocity = ShiftingVelocity::Max;
    p.shiftingCoefficient = 4;
    return p;
  }

  /// A scene that asks for density summation and says nothing of the density diffusion or the
  /// shifting gets neither: the specification's method is one key away (`"density":
  /// "summation"`); summation with shifting is a choice to make explicitly (it breaks up free
  /// surfaces in the dam breaks, docs/validation).
  void completeDefaults(const std::function<bool(std::string_view)>& given) {
    if (density != DensityMethod::Summation) return;
    if (!given("density_diffusion")) densityDiffusion = 0;
    if (!given("shifting")) shifting = ShiftingMethod::None;
  }

  /// Rules between fields, "key: ..." each (the ranges are the visitor's).
  std::vector<std::string> crossProblems() const {
    std::vector<std::string> e;
    if (densityDiffusion > 0 && density != DensityMethod::Continuity)
      e.push_back(
          "density_diffusion: needs density = \"continuity\" (delta-SPH diffuses the integrated density), got " +
          formatNumber(densityDiffusion) + " with \"summation\"");
    return e;
  }

  /// Every problem with these values, one line each, naming the field by its scene key.
  std::vector<std::string> validate() const {
    WcsphParams copy = *this;
    auto e = rangeProblems(copy);
    for (auto& s : crossProblems()) e.push_back(std::move(s));
    return e;
  }
};

}  // namespace sph
