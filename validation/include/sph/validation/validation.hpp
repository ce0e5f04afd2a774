#pragma once
// Validation cases: sphkit against experiments and analytic solutions (docs/validation/report.md).
//
// Each case loads its scene from validation/scenes/, runs it at one or more resolutions,
// measures what the reference measured (probes.hpp), writes the time series as CSV and
// computes error metrics against the reference data in validation/data/ (copies of the
// published tables, with their provenance headers). `sphkit validate` runs them and
// validation/report.py turns the CSVs and summary.json into the report and its plots; the
// tests in tests/validation run the low-resolution versions and check the metrics.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace sph::validation {

/// A reference table: the numeric columns of a CSV whose header block lines start with '#'.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  ///< NaN where a cell is empty
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};
Table readTable(const std::filesystem::path& csv);

/// Linear interpolation of y(x) at xq (x increasing); clamps outside the range.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq);

struct Metric {
  std::string key;  ///< machine name, e.g. "front_rms_dev"
  double value = 0;
  std::string unit;  ///< "", "%", "s", ...
  std::string what;  ///< one line for the report's table
};

/// One run of a case at one resolution.
struct RunResult {
  std::string label;      ///< e.g. "a/dx = 40"
  double resolution = 0;  ///< particles across the reference length (a, H, ...)
  double spacing = 0;     ///< m
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  double simTime = 0;  ///< s
  double wallSeconds = 0;
  double soundSpeed = 0;         ///< m/s
  std::vector<std::string> csv;  ///< files written, relative to the case folder
  std::vector<Metric> metrics;
  double metric(const std::string& key) const;  ///< NaN if absent
};

struct CaseResult {
  std::string name, title;
  std::vector<RunResult> runs;
  std::vector<std::string> notes;  ///< findings for the report (one paragraph each)
};

enum class Resolution { Low, High };

/// The density scheme of a run: the scene's own (the solver's defaults: continuity density with
/// delta-SPH diffusion and particle shifting), or the specification's method for comparison,
/// density summation without diffusion or shifting (`wcsph.density = summation`, which takes
/// both away where the scene does not set them).
enum class Scheme { Default, Summation };

struct Options {
  Resolution resolution = Resolution::Low;
  std::filesystem::path validationDir;  ///< holds scenes/ and data/ (default: the source tree's)
  std::filesystem::path outDir;         ///< CSVs go to outDir/<case>/; empty: no files
  std::ostream* log = nullptr;          ///< progress lines, or nullptr
  std::vector<std::string> overrides;   ///< `--set` values applied to every case's scene (diagnostics)
  double supportRatio = 2;              ///< kernel support radius in spacings, for the cases that set it per resolution
                                        ///< (all but Taylor-Green, which runs its own 4 and 10)
  bool schemeRuns = true;               ///< also the runs with the runner's own density scheme (summation), which a
                                        ///< configuration that sets the scheme itself makes duplicates
};

/// The folder with scenes/ and data/ compiled in (this source tree's validation/).
std::filesystem::path defaultValidationDir();

// --- the cases, one function per run so tests can choose a resolution ---

/// Case 1: Martin & Moyce (1952) dam break, n^2 = 2, with a / dx = particlesAcross, run to
/// endT (in units of T = t sqrt(2g/a)). Metrics: front_rms_dev, front_max_dev (Z = z/a, at the
/// data's T points up to endT), front_max_rel_T25 (max |Z - Z_exp| / Z_exp for T <= 2.5, %),
/// front_shift_T (the shift of simulated T that minimises the RMS deviation), height_rms_dev
/// and height_max_dev (H = h/2a at the data's tau points reached).
RunResult runMartinMoyce(const Options& o, int particlesAcross, double endT);
/// Case 2: hydrostatic tank (2D or 3D) with H / dx = layers, run for endTime seconds.
/// Metrics: pressure_interior_max_rel (max over layers deeper than 2h of |p - rho0 g (H-y)| / (rho0 g (H-y)),
/// %), pressure_l2 (RMS of p - p_exact over all layers / rho0 g H, %), density_max_dev
/// (max |rho - rho_EOS(p_exact)| / rho0 in the interior, %), ke_final (kinetic energy / (M g H)),
/// surface_std (std of the free surface height across the tank / dx), surface_offset
/// (mean surface height - H, / dx), wall_min_gap (closest approach of a particle to a wall / dx).
RunResult runHydrostatic(const Options& o, int dimension, int layers, double endTime, Scheme scheme = Scheme::Default);
/// Case 5: Lobovsky et al. (2014) dam break, H = 0.3 m, H / dx = layers, to endT in units of
/// t sqrt(g/H). Metrics: p1_arrival_T, p1_arrival_dev (simulated - measured arrival at sensor 1),
/// p1_post_level, p1_post_dev (mean p/(rho g H) over 3 <= T <= 5), gauge_rms_H2..H4.
RunResult runLobovsky(const Options& o, int layers, double endT, Scheme scheme = Scheme::Default);

/// Case 6: SPHERIC Test 2 (Kleefsman et al. 2005), the 3D dam break onto a box, at spacing dx to
/// endTime s with `solver` (wcsph, pbf). Metrics: p1_arrival_t, p1_arrival_dev (first t with
/// P1 >= 1 kPa, simulated - measured), p1_post_level (kPa) and pK_post_dev (%, K = 1..8: the
/// mean pressure over 0.5 <= t <= 1.5 s against the experiment's), p1_peak, hK_rms_pct (RMS of
/// the water height - measured over the run / the gauge's largest measured height, %),
/// solid_pushbacks, max_compression.
RunResult runSphericTest2(const Options& o, double dx, double endTime, const std::string& solver = "wcsph");
/// Case 3: start-up of plane Poiseuille flow (Morris, Fox & Zhu 1997), 2D, plates at y = 0 and
/// y = L (no-slip), periodic along x, body force F along x from rest, L / dx = layers, run to
/// s = nu t / L^2 = endS. The velocity is compared layer by layer (rows of height dx, mean vx
/// over the columns) with the series solution (poiseuilleSeries) at the layer's mean height.
/// Metrics: l2_s<S> (||u - u_exact|| / ||u_exact|| over the layers, %, at each reference time S
/// of validation/data/analytic_poiseuille_startup_morris1997.csv: 0.02, 0.0225, 0.045, 0.1,
/// 0.1125, 0.2, 1), l2_max (the largest of them), l2_steady (the end state against the steady
/// profile 4 eta (1 - eta)), umax_steady_dev (fastest layer at the end against the steady
/// profile there, %).
RunResult runPoiseuille(const Options& o, int layers, double endS = 1.0);
/// u / u_max of the start-up series at eta = y/L and s = nu t / L^2 (200 terms; s = infinity:
/// the steady profile 4 eta (1 - eta)).
double poiseuilleSeries(double eta, double s);
/// The reference times s of the Poiseuille table, in increasing order.
const std::vector<double>& poiseuilleTimes();
/// Case 4: Taylor-Green vortex 2D, periodic [0, L]^2, n x n particles, U = 1, run to endTime
/// seconds; the scene (validation/scenes/taylor_green_2d.json) gives nu, c0, the kernel and its
/// support as a multiple of the spacing (supportRatio > 0 replaces that multiple). The runner sets the analytic
/// velocity field (and, with the continuity density, the density of the analytic pressure field) after loading the
/// scene. Metrics: decay_umax_dev, decay_ke_dev, decay_mode_dev (decay rate fitted by least squares to log max|v|, to
/// half of log E_k and to log of the amplitude of the Taylor-Green mode (the mass-weighted projection of the velocity
/// field onto it) over fitFrom <= t <= fitTo, relative to the exact b = -8 pi^2 nu / L^2, %), umax_max_rel (max over
/// the run of |umax - U exp(b t)| / (U exp(b t)), %), umax_end_ratio, mode_max_rel, ke_end_ratio.
RunResult runTaylorGreen(const Options& o, int n, double endTime, double supportRatio = 0, double fitFrom = 0.1,
                         double fitTo = 1.0);

/// A case: runs its resolutions and collects the results.
struct CaseInfo {
  std::string name;  ///< as given to `sphkit validate`
  std::string title;
  std::function<CaseResult(const Options&)> run;
};
const std::vector<CaseInfo>& cases();

/// Writes summary.json (every case, run and metric) into o.outDir.
void writeSummary(const Options& o, const std::vector<CaseResult>& results, const std::string& command);

}  // namespace sph::validation
