#include "sph/validation/validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sph/io/atomic_file.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/probes.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"
#include "sph/solvers/registry.hpp"
#include "sph/solvers/solver_base.hpp"

namespace fs = std::filesystem;

namespace sph::validation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kG = 9.81;
constexpr double kRho0 = 1000;

std::string fmt(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// A CSV written row by row (9 significant digits) and saved atomically at the end.
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header) {
    for (std::size_t i = 0; i < header.size(); ++i) s_ << (i ? "," : "") << header[i];
    s_ << "\n";
  }
  void row(const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) s_ << (i ? "," : "") << fmt(v[i], "%.9g");
    s_ << "\n";
  }
  void comment(const std::string& c) { pre_ += "# " + c + "\n"; }
  /// Writes to dir/name when dir is set; records name in files.
  void save(const fs::path& dir, const std::string& name, std::vector<std::string>& files) const {
    if (dir.empty()) return;
    fs::create_directories(dir);
    writeFileAtomic(dir / name, pre_ + s_.str());
    files.push_back(name);
  }

 private:
  std::string pre_;
  std::ostringstream s_;
};

fs::path caseDir(const Options& o, const std::string& name) {
  return o.outDir.empty() ? fs::path() : o.outDir / name;
}

void logLine(const Options& o, const std::string& s) {
  if (o.log) *o.log << s << std::endl;
}

template <int D>
std::unique_ptr<Simulation<D>> load(const Options& o, const std::string& scene,
                                    const std::vector<std::string>& overrides) {
  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  std::vector<std::string> all = overrides;
  // Each run takes the user's overrides except those of another solver's section: in a case that
  // runs several solvers (SPHERIC Test 2), `--set wcsph.alpha=0.01` is meant for the WCSPH runs
  // and `--set dfsph.viscosity=1e-3` for the DFSPH ones, and either would give the other solver's
  // run a section it rejects. A removal (`wcsph=null`) always applies. The run's solver is the one
  // the loader will see: the scene file's after every override (`solver=` is never left out).
  const fs::path file = dir / "scenes" / scene;
  std::vector<std::string> merged = overrides;  // in the order the loader applies them
  merged.insert(merged.end(), o.overrides.begin(), o.overrides.end());
  const std::string runSolver = sceneSolver(file, merged);
  for (const auto& s : o.overrides) {
    const std::string section = s.substr(0, s.find_first_of(".="));
    if (section != runSolver && s != section + "=null" && findSolver(section)) {
      logLine(o, "  (--set " + s + " is not applied to this run: its solver is " + runSolver + ")");
      continue;
    }
    all.push_back(s);
  }
  AnySimulation any = loadSimulation(file, all);
  if (any->dimension() != D) throw std::runtime_error(scene + ": expected a " + std::to_string(D) + "D scene");
  return std::unique_ptr<Simulation<D>>(static_cast<Simulation<D>*>(any.release()));
}

std::vector<std::string> resolutionOverrides(const Options& o, double dx, double endTime,
                                             Scheme scheme = Scheme::Default) {
  std::vector<std::string> v{"particle_spacing=" + fmt(dx, "%.17g"),
                             "kernel.support_radius=" + fmt(o.supportRatio * dx, "%.17g"),
                             "time.end=" + fmt(endTime, "%.17g")};
  if (scheme == Scheme::Summation) v.push_back("wcsph.density=summation");
  return v;
}

// Run labels and CSV suffixes name the scheme when it is not the scene's own.
std::string schemeLabel(Scheme s) {
  return s == Scheme::Summation ? ", summation" : "";
}
std::string schemeTag(Scheme s) {
  return s == Scheme::Summation ? "_summation" : "";
}

/// The solver's speed of sound when it reports one (weakly compressible solvers), else NaN.
double soundSpeedOf(const SimulationBase& sim) {
  for (const auto& d : sim.diagnostics())
    if (d.key == "sound_speed") return d.value;
  return kNaN;
}

/// A parameter of the simulation's solver by its scene key (NaN if it has none).
double paramOf(SimulationBase& sim, std::string_view key) {
  for (const auto& p : sim.params())
    if (p.info.key == key) return p.number();
  return kNaN;
}

/// A choice parameter's value by key ("" if none).
std::string choiceOf(SimulationBase& sim, std::string_view key) {
  for (const auto& p : sim.params())
    if (p.info.key == key) return p.choiceName();
  return "";
}

/// Steps `sim` to its end time, calling sample() at the start and after the first step past
/// each multiple of `interval` seconds (and at the end).
template <int D, class F>
void runSampled(Simulation<D>& sim, double interval, RunResult& r, F&& sample) {
  const auto t0 = std::chrono::steady_clock::now();
  sample();
  double next = interval;
  while (!sim.finished()) {
    sim.step(sim.endTime() - sim.time());
    if (sim.time() >= next - 1e-12 || sim.finished()) {
      sample();
      while (next <= sim.time() + 1e-12) next += interval;
    }
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = sim.stepCount();
  r.simTime = sim.time();
  r.particles = sim.particleCount();
  r.soundSpeed = soundSpeedOf(sim);
}

void addMetric(RunResult& r, std::string key, double v, std::string unit, std::string what) {
  r.metrics.push_back({std::move(key), v, std::move(unit), std::move(what)});
}

/// Least-squares line y = intercept + slope x through the points with lo <= x <= hi (NaN
/// where fewer than two).
struct Line {
  double slope = kNaN, intercept = kNaN;
};
Line fitLine(const std::vector<double>& x, const std::vector<double>& y, double lo = -INFINITY, double hi = INFINITY) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lo - 1e-9 || x[i] > hi + 1e-9 || !std::isfinite(y[i])) continue;
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i], ++n;
  }
  if (n < 2) return {};
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {slope, (sy - slope * sx) / n};
}
double fitSlope(const std::vector<double>& x, const std::vector<double>& y, double lo, double hi) {
  return fitLine(x, y, lo, hi).slope;
}

/// The first t[i] with v[i] >= threshold (NaN if none).
double firstAtLeast(const std::vector<double>& t, const std::vector<double>& v, double threshold) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] >= threshold) return t[i];
  return kNaN;
}

/// The mean of v[i] over lo <= t[i] <= hi, NaN values left out (NaN if none).
double meanOver(const std::vector<double>& t, const std::vector<double>& v, double lo, double hi) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= lo && t[i] <= hi && !std::isnan(v[i])) s += v[i], ++n;
  return n ? s / n : kNaN;
}

struct Deviation {
  double rms = kNaN, maxAbs = kNaN, maxRel = kNaN, rmsRel = kNaN;
  int points = 0;
};

/// Deviation of the simulated curve ys(xs) from the reference points (xr, yr) with
/// xlo < xr <= xhi (rel: |dev| / |yr|).
Deviation deviation(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& xr,
                    const std::vector<double>& yr, double xlo, double xhi, double shift = 0) {
  Deviation d;
  double s2 = 0, mx = 0, mr = 0, sr2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < xr.size(); ++i) {
    if (!(xr[i] > xlo && xr[i] <= xhi) || std::isnan(yr[i])) continue;
    const double dev = interpolate(xs, ys, xr[i] - shift) - yr[i];
    s2 += dev * dev;
    mx = std::max(mx, std::abs(dev));
    if (yr[i] != 0) mr = std::max(mr, std::abs(dev / yr[i])), sr2 += (dev / yr[i]) * (dev / yr[i]);
    ++n;
  }
  if (n == 0) return d;
  d.rms = std::sqrt(s2 / n), d.maxAbs = mx, d.maxRel = mr, d.rmsRel = std::sqrt(sr2 / n), d.points = n;
  return d;
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// Tables

const std::vector<double>& Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  throw std::runtime_error("reference table has no column " + name);
}

Table readTable(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read reference data " + csv.string());
  Table t;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) out.push_back(cell);
    if (!l.empty() && l.back() == ',') out.push_back("");
    return out;
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (t.names.empty()) {
      t.names = split(line);
      t.columns.resize(t.names.size());
      continue;
    }
    const auto cells = split(line);
    for (std::size_t i = 0; i < t.names.size(); ++i) {
      double v = kNaN;
      if (i < cells.size() && !cells[i].empty()) {
        try {
          v = std::stod(cells[i]);
        } catch (const std::exception&) {
          v = kNaN;  // a label column (e.g. "sensor1_y3mm")
        }
      }
      t.columns[i].push_back(v);
    }
  }
  return t;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  if (x.empty()) return kNaN;
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double f = (xq - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

double RunResult::metric(const std::string& key) const {
  for (const auto& m : metrics)
    if (m.key == key) return m.value;
  return kNaN;
}

fs::path defaultValidationDir() {
  return fs::path(SPH_VALIDATION_DIR);
}

// ----------------------------------------------------------------------------------------------
// Case 1: Martin & Moyce dam break

RunResult runMartinMoyce(const Options& o, int particlesAcross, double endT) {
  const double a = 0.05715;  // the scene's column width, m
  const double dx = a / particlesAcross;
  const double Tscale = std::sqrt(2 * kG / a), tauScale = std::sqrt(kG / a);
  auto sim = load<2>(o, "martin_moyce_2d.json", resolutionOverrides(o, dx, endT / Tscale));
  RunResult r;
  r.label = "a/dx = " + std::to_string(particlesAcross);
  r.resolution = particlesAcross;
  r.spacing = dx;
  const Real h = static_cast<Real>(2 * dx);
  std::vector<double> T, Z, tau, H;
  CsvWriter csv({"t", "T", "Z", "tau", "H"});
  csv.comment("Martin & Moyce (1952) dam break, sphkit, a = 0.05715 m, a/dx = " + std::to_string(particlesAcross));
  csv.comment("T = t sqrt(2g/a), Z = surge front / a; tau = t sqrt(g/a), H = water height at the back wall / 2a");
  runSampled(*sim, 0.01 / Tscale, r, [&] {
    const auto& P = sim->solver().particles();
    const double t = sim->time();
    const double front = surgeFront<2>(P, h, 0.0) + dx / 2;  // the particle stands for a cell of width dx
    // the residual column, on the line one support radius from the back wall (a full kernel)
    const double height = probeWaterHeight<2>(P, Vec<2>(static_cast<Real>(h), 0), h, static_cast<Real>(dx));
    T.push_back(t * Tscale), Z.push_back(front / a), tau.push_back(t * tauScale), H.push_back(height / (2 * a));
    csv.row({t, T.back(), Z.back(), tau.back(), H.back()});
  });
  csv.save(caseDir(o, "dam_break"), "front_n" + std::to_string(particlesAcross) + ".csv", r.csv);

  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  const Table front = readTable(dir / "data" / "martin_moyce_1952_n2eq2_surge_front_table2.csv");
  const Table height = readTable(dir / "data" / "martin_moyce_1952_n2eq2_residual_height_table6.csv");
  const double Tend = T.back();
  const Deviation dz = deviation(T, Z, front.column("T"), front.column("Z"), 0, Tend);
  const Deviation dz25 = deviation(T, Z, front.column("T"), front.column("Z"), 0, std::min(2.5, Tend));
  addMetric(r, "front_rms_dev", dz.rms, "",
            "RMS of Z - Z_exp at the " + std::to_string(dz.points) + " data points with T <= " + fmt(Tend, "%.2f"));
  addMetric(r, "front_max_dev", dz.maxAbs, "", "max |Z - Z_exp| at the same points");
  addMetric(r, "front_max_rel", 100 * dz.maxRel, "%", "max |Z - Z_exp| / Z_exp at the same points");
  addMetric(r, "front_max_rel_T25", 100 * dz25.maxRel, "%", "max |Z - Z_exp| / Z_exp for T <= 2.5");
  // Diagnostic: the delay of the experiment (gate release) that best explains the difference.
  double bestShift = 0, bestRms = dz.rms;
  for (double s = -0.5; s <= 0.5 + 1e-9; s += 0.005) {
    const Deviation ds = deviation(T, Z, front.column("T"), front.column("Z"), 0, Tend, s);
    if (ds.rms < bestRms) bestRms = ds.rms, bestShift = s;
  }
  addMetric(r, "front_shift_T", bestShift, "",
            "shift of the simulated T that minimises the RMS (positive: the simulation runs ahead of the data)");
  addMetric(r, "front_rms_dev_shifted", bestRms, "", "RMS of Z - Z_exp after that shift");
  // With the gate-release correction of Lethe's validation script (+0.175 in T, fixed a priori,
  // not fitted here), from the second data point on (the correction cannot apply to the start).
  const Deviation dg = deviation(T, Z, front.column("T"), front.column("Z"), 0.8, std::min(3.4, Tend), 0.175);
  addMetric(r, "front_gate_rms_rel", 100 * dg.rmsRel, "%",
            "RMS of (Z - Z_exp) / Z_exp for 0.8 <= T <= 3.4 with the simulated T delayed by 0.175 (Lethe's "
            "gate-release correction)");
  addMetric(r, "front_gate_max_rel", 100 * dg.maxRel, "%", "max of the same");
  // A numerical peer: the MPS computation of Koshizuka & Oka (1996) in the same geometry.
  const Table mps = readTable(dir / "data" / "koshizuka_oka_1996_mps_pysph.csv");
  const Deviation dk = deviation(T, Z, mps.column("T"), mps.column("Z"), 0.3, std::min(3.0, Tend));
  addMetric(r, "front_mps_max_rel", 100 * dk.maxRel, "%",
            "max |Z - Z_MPS| / Z_MPS against the MPS computation of Koshizuka & Oka (1996), 0.3 < T <= 3 (a numerical "
            "peer, not an experiment)");
  const double tauEnd = tau.back();
  const Deviation dh = deviation(tau, H, height.column("tau"), height.column("H"), 0, tauEnd);
  addMetric(r, "height_rms_dev", dh.rms, "",
            "RMS of H - H_exp at the " + std::to_string(dh.points) + " data points with tau <= " + fmt(tauEnd, "%.2f"));
  addMetric(r, "height_max_dev", dh.maxAbs, "", "max |H - H_exp| at the same points");
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  dam_break " + r.label + ": " + std::to_string(r.particles) + " particles, " + std::to_string(r.steps) +
                 " steps, " + fmt(r.wallSeconds, "%.1f") + " s; front RMS dev " + fmt(dz.rms, "%.3f") +
                 ", max rel (T<=2.5) " + fmt(100 * dz25.maxRel, "%.1f") + " %");
  return r;
}

// ----------------------------------------------------------------------------------------------
// Case 2: hydrostatic tank

namespace {

template <int D>
RunResult hydrostatic(const Options& o, int layers, double endTime, Scheme scheme) {
  const double Hf = D == 2 ? 0.2 : 0.1;  // the scenes' water depth, m
  const double dx = Hf / layers;
  auto sim =
      load<D>(o, D == 2 ? "hydrostatic_2d.json" : "hydrostatic_3d.json", resolutionOverrides(o, dx, endTime, scheme));
  const std::string name = D == 2 ? "hydrostatic_2d" : "hydrostatic_3d";
  RunResult r;
  r.label = "H/dx = " + std::to_string(layers) + schemeLabel(scheme);
  r.resolution = layers;
  r.spacing = dx;
  const auto& scene = sim->scene();
  Vec<D> lo, hi;
  for (int k = 0; k < D; ++k)
    lo[k] = static_cast<Real>(scene.domainMin[k]), hi[k] = static_cast<Real>(scene.domainMax[k]);
  double mass = 0;
  for (Real m : sim->solver().particles().mass) mass += m;
  const double energyScale = mass * kG * Hf;
  double wallGap = std::numeric_limits<double>::infinity(), keMaxLate = 0;
  CsvWriter ts({"t", "ke_over_MgH", "max_speed", "max_compression", "wall_min_gap_over_dx", "p_mid_over_exact"});
  // a pressure sensor at half depth on the centre line
  Vec<D> mid;
  for (int k = 0; k < D - 1; ++k) mid[k] = static_cast<Real>(0.5 * (lo[k] + hi[k]));
  mid[D - 1] = static_cast<Real>(Hf / 2);
  ts.comment("hydrostatic tank " + std::to_string(D) + "D, H = " + fmt(Hf) + " m, dx = " + fmt(dx) + " m");
  runSampled(*sim, 0.01, r, [&] {
    const auto& P = sim->solver().particles();
    double ke = 0, vmax = 0, comp = 0, gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double v2 = glm::dot(P.velocity[i], P.velocity[i]);
      ke += 0.5 * P.mass[i] * v2;
      vmax = std::max(vmax, std::sqrt(v2));
      comp = std::max(comp, (P.density[i] - kRho0) / kRho0);
      for (int k = 0; k < D; ++k) {
        gap = std::min(gap, double(P.position[i][k] - lo[k]));
        if (k < D - 1) gap = std::min(gap, double(hi[k] - P.position[i][k]));  // the lid is never reached
      }
    }
    wallGap = std::min(wallGap, gap / dx);
    if (sim->time() >= 0.5 * endTime) keMaxLate = std::max(keMaxLate, ke / energyScale);
    const double pMid = probePressure<D>(P, mid, static_cast<Real>(2 * dx)) / (kRho0 * kG * Hf / 2);
    ts.row({sim->time(), ke / energyScale, vmax, comp, gap / dx, pMid});
  });
  const fs::path cdir = caseDir(o, name);
  const std::string tag = "_n" + std::to_string(layers) + schemeTag(scheme);
  ts.save(cdir, "timeseries" + tag + ".csv", r.csv);

  // Final state: layer means of the pressure against rho0 g (H - y).
  const auto& P = sim->solver().particles();
  const double pScale = kRho0 * kG * Hf;
  std::vector<double> sumP(static_cast<std::size_t>(layers) + 2, 0), sumY(sumP.size(), 0), cnt(sumP.size(), 0);
  double densMax = 0, densSum = 0;
  int densN = 0;
  const double h = 2 * dx;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double y = P.position[i][D - 1];
    const std::size_t b = std::min(sumP.size() - 1, static_cast<std::size_t>(std::max(0.0, std::floor(y / dx))));
    sumP[b] += P.pressure[i], sumY[b] += y, cnt[b] += 1;
    const double depth = Hf - y;
    if (depth > h) {
      const double rhoEx = sim->solver().densityForPressure(static_cast<Real>(kRho0 * kG * depth));
      const double dev = std::abs(P.density[i] - rhoEx) / kRho0;
      densMax = std::max(densMax, dev), densSum += dev, ++densN;
    }
  }
  // Least-squares line p = p0 + s y through the particles deeper than h: the profile's slope
  // against -rho0 g and its bottom value against rho0 g H.
  std::vector<double> fitY, fitP;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double y = P.position[i][D - 1];
    if (Hf - y <= h) continue;
    fitY.push_back(y), fitP.push_back(P.pressure[i]);
  }
  const Line fit = fitLine(fitY, fitP);
  const double slope = fit.slope, p0 = fit.intercept;
  CsvWriter prof({"y_over_H", "p_over_rho0gH", "p_exact_over_rho0gH", "particles"});
  prof.comment("hydrostatic tank " + std::to_string(D) + "D at t = " + fmt(sim->time()) +
               " s: mean pressure of each layer of height dx");
  double interiorMax = 0, l2 = 0;
  int l2n = 0;
  for (std::size_t b = 0; b < sumP.size(); ++b) {
    if (cnt[b] == 0) continue;
    const double y = sumY[b] / cnt[b], p = sumP[b] / cnt[b], pex = kRho0 * kG * std::max(0.0, Hf - y);
    prof.row({y / Hf, p / pScale, pex / pScale, cnt[b]});
    l2 += (p - pex) * (p - pex), ++l2n;
    if (Hf - y > h) interiorMax = std::max(interiorMax, std::abs(p - pex) / pex);
  }
  prof.save(cdir, "profile" + tag + ".csv", r.csv);
  // What a pressure sensor sees: the SPH-interpolated pressure (probePressure) on the vertical
  // centre line of the tank, every dx/2.
  CsvWriter line({"y_over_H", "p_over_rho0gH", "p_exact_over_rho0gH"});
  double probeMax = 0;
  for (double y = dx / 2; y < Hf; y += dx / 2) {
    Vec<D> x;
    for (int k = 0; k < D - 1; ++k) x[k] = static_cast<Real>(0.5 * (lo[k] + hi[k]));
    x[D - 1] = static_cast<Real>(y);
    const double p = probePressure<D>(P, x, static_cast<Real>(h)), pex = kRho0 * kG * (Hf - y);
    line.row({y / Hf, p / pScale, pex / pScale});
    if (Hf - y > h && y > h) probeMax = std::max(probeMax, std::abs(p - pex) / pex);
  }
  line.save(cdir, "probe_line" + tag + ".csv", r.csv);
  CsvWriter parts({"y_over_H", "p_over_rho0gH"});
  for (std::size_t i = 0; i < P.size(); ++i) parts.row({P.position[i][D - 1] / Hf, P.pressure[i] / pScale});
  parts.save(cdir, "particles" + tag + ".csv", r.csv);

  // Free surface: the top particle of each column of the lattice (+ dx/2, the cell it stands for).
  const int across = static_cast<int>(std::lround((hi[0] - lo[0]) / dx));
  const int cols = D == 2 ? across : across * across;
  std::vector<double> top(static_cast<std::size_t>(cols), -1e30);
  for (std::size_t i = 0; i < P.size(); ++i) {
    int c = std::clamp(static_cast<int>((P.position[i][0] - lo[0]) / dx), 0, across - 1);
    if constexpr (D == 3) c += across * std::clamp(static_cast<int>((P.position[i][1] - lo[1]) / dx), 0, across - 1);
    top[static_cast<std::size_t>(c)] =
        std::max(top[static_cast<std::size_t>(c)], double(P.position[i][D - 1]) + dx / 2);
  }
  double sm = 0, s2 = 0;
  int nc = 0;
  for (double t : top)
    if (t > -1e29) sm += t, s2 += t * t, ++nc;
  const double mean = sm / nc, sd = std::sqrt(std::max(0.0, s2 / nc - mean * mean));
  // The same surface as wave gauges see it (probeWaterHeight: the colour function's 1/2 level),
  // on lines every dx at least h from the side walls; unlike the top particle per lattice
  // column it does not depend on how the particles are packed under the surface.
  double gs = 0, gs2 = 0;
  int gn = 0;
  for (double gx = lo[0] + 2 * dx; gx <= hi[0] - 2 * dx + 1e-12; gx += dx) {
    Vec<D> foot;
    for (int k = 0; k < D - 1; ++k) foot[k] = static_cast<Real>(0.5 * (lo[k] + hi[k]));
    foot[0] = static_cast<Real>(gx);
    foot[D - 1] = lo[D - 1];
    const double g = probeWaterHeight<D>(P, foot, static_cast<Real>(h), static_cast<Real>(dx));
    gs += g, gs2 += g * g, ++gn;
  }
  const double gmean = gs / gn, gsd = std::sqrt(std::max(0.0, gs2 / gn - gmean * gmean));
  const double keEnd = [&] {
    double ke = 0;
    for (std::size_t i = 0; i < P.size(); ++i) ke += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    return ke / energyScale;
  }();

  addMetric(r, "pressure_interior_max_rel", 100 * interiorMax, "%",
            "max over layers deeper than h of |p - rho0 g (H - y)| / (rho0 g (H - y)), at the end");
  addMetric(r, "pressure_fit_slope_dev", 100 * (slope / (-kRho0 * kG) - 1), "%",
            "slope of the least-squares line p(y) through the particles deeper than h, relative to -rho0 g");
  addMetric(r, "pressure_fit_bottom_dev", 100 * (p0 / pScale - 1), "%",
            "that line's value at the bottom, relative to rho0 g H");
  addMetric(r, "pressure_probe_max_rel", 100 * probeMax, "%",
            "max over the centre line (farther than h from the bed and the surface) of |p_probe - rho0 g (H - y)| / "
            "(rho0 g (H - y)), p_probe the SPH-interpolated pressure (a sensor)");
  addMetric(r, "pressure_l2", 100 * std::sqrt(l2 / std::max(1, l2n)) / pScale, "%",
            "RMS over all layers of (p - rho0 g (H - y)) / (rho0 g H)");
  addMetric(r, "density_max_dev", 100 * densMax, "%",
            "max |rho - rho_EOS(rho0 g (H - y))| / rho0 of the particles deeper than h");
  addMetric(r, "density_mean_dev", 100 * densSum / std::max(1, densN), "%", "mean of the same");
  addMetric(r, "ke_final", keEnd, "", "kinetic energy / (M g H) at the end");
  addMetric(r, "ke_max_late", keMaxLate, "", "largest kinetic energy / (M g H) in the second half of the run");
  addMetric(r, "surface_std", sd / dx, "dx", "standard deviation of the free-surface height across the tank");
  addMetric(
      r, "surface_gauge_std", gsd / dx, "dx",
      "standard deviation of the water height a gauge measures (colour function 1/2) across the tank's centre line");
  addMetric(r, "surface_offset", (mean - Hf) / dx, "dx",
            "mean free-surface height - H (compression lowers it by about H gH/(2 c0^2))");
  addMetric(r, "wall_min_gap", wallGap, "dx",
            "closest approach of a particle to the bottom or a side wall over the run (starts at 0.5)");
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  " + name + " " + r.label + ": " + std::to_string(r.particles) + " particles, " +
                 std::to_string(r.steps) + " steps, " + fmt(r.wallSeconds, "%.1f") +
                 " s; interior pressure max error " + fmt(100 * interiorMax, "%.2f") + " %");
  return r;
}

}  // namespace

RunResult runHydrostatic(const Options& o, int dimension, int layers, double endTime, Scheme scheme) {
  return dimension == 2 ? hydrostatic<2>(o, layers, endTime, scheme) : hydrostatic<3>(o, layers, endTime, scheme);
}

// ----------------------------------------------------------------------------------------------
// Case 5: Lobovsky et al. 2014

RunResult runLobovsky(const Options& o, int layers, double endT, Scheme scheme) {
  const double H = 0.3, L = 1.61;
  const double dx = H / layers;
  const double Tscale = std::sqrt(kG / H);
  auto sim = load<2>(o, "lobovsky_2d.json", resolutionOverrides(o, dx, endT / Tscale, scheme));
  RunResult r;
  r.label = "H/dx = " + std::to_string(layers) + schemeLabel(scheme);
  r.resolution = layers;
  r.spacing = dx;
  const Real h = static_cast<Real>(2 * dx);
  const double sensorY[] = {0.003, 0.015, 0.030, 0.080};
  const double gaugeX[] = {0.300, 0.865, 1.114, 1.3625};
  std::vector<double> T;
  std::vector<std::vector<double>> p(4), g(4);
  CsvWriter csv({"t", "T", "p1", "p2", "p3", "p4", "h1", "h2", "h3", "h4"});
  csv.comment("Lobovsky et al. (2014) dam break H = 0.3 m, sphkit, H/dx = " + std::to_string(layers));
  csv.comment(
      "T = t sqrt(g/H); pK = pressure at sensor K on the right wall (y = 3, 15, 30, 80 mm) / (rho0 g H); "
      "hK = water height at gauge K (x = 0.3, 0.865, 1.114, 1.3625 m) / H");
  runSampled(*sim, 0.005 / Tscale, r, [&] {
    const auto& P = sim->solver().particles();
    std::vector<double> row{sim->time(), sim->time() * Tscale};
    T.push_back(row[1]);
    for (int k = 0; k < 4; ++k) {
      p[k].push_back(probePressure<2>(P, Vec<2>(static_cast<Real>(L), static_cast<Real>(sensorY[k])), h) /
                     (kRho0 * kG * H));
      row.push_back(p[k].back());
    }
    for (int k = 0; k < 4; ++k) {
      g[k].push_back(probeWaterHeight<2>(P, Vec<2>(static_cast<Real>(gaugeX[k]), 0), h, static_cast<Real>(dx)) / H);
      row.push_back(g[k].back());
    }
    csv.row(row);
  });
  csv.save(caseDir(o, "lobovsky"), "probes_n" + std::to_string(layers) + schemeTag(scheme) + ".csv", r.csv);

  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  const Table pe = readTable(dir / "data" / "lobovsky2014_H300_pressure_event5.csv");
  const Table we = readTable(dir / "data" / "lobovsky2014_H300_water_levels.csv");
  // Arrival: the first time p/(rho g H) reaches 0.3 (the same rule for both; the measured rise
  // from 0.1 to 0.5 takes 0.001 in T).
  const double arrSim = firstAtLeast(T, p[0], 0.3), arrExp = firstAtLeast(pe.column("T"), pe.column("p_sensor1"), 0.3);
  addMetric(r, "p1_arrival_T", arrSim, "",
            "arrival of the surge at sensor 1 (y = 3 mm): first T with p/(rho g H) >= 0.3 (measured: " +
                fmt(arrExp, "%.3f") + ")");
  addMetric(r, "p1_arrival_dev", arrSim - arrExp, "", "simulated - measured arrival, in T = t sqrt(g/H)");
  const double postSim = meanOver(T, p[0], 3, 5), postExp = meanOver(pe.column("T"), pe.column("p_sensor1"), 3, 5);
  addMetric(r, "p1_post_level", postSim, "",
            "mean p/(rho g H) at sensor 1 over 3 <= T <= 5 (measured: " + fmt(postExp, "%.3f") + ")");
  addMetric(r, "p1_post_dev", 100 * (postSim - postExp) / postExp, "%", "relative deviation of that level");
  const double peakSim = *std::max_element(p[0].begin(), p[0].end());
  addMetric(
      r, "p1_peak", peakSim, "",
      "largest p/(rho g H) at sensor 1 (measured in event 5: 3.04; impact peaks scatter widely between repetitions)");
  const char* gaugeCols[] = {"h_H1_2", "h_H2_3", "h_H3_3", "h_H4_4"};
  for (int k = 0; k < 4; ++k) {
    const Deviation d = deviation(T, g[k], we.column("T"), we.column(gaugeCols[k]), 0, T.back());
    addMetric(r, "gauge_rms_H" + std::to_string(k + 1), d.rms, "",
              std::string("RMS of h/H - measured (") + gaugeCols[k] + ") at gauge H" + std::to_string(k + 1) +
                  " (x = " + fmt(gaugeX[k]) + " m), T <= " + fmt(T.back(), "%.1f"));
  }
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  lobovsky " + r.label + ": " + std::to_string(r.particles) + " particles, " + std::to_string(r.steps) +
                 " steps, " + fmt(r.wallSeconds, "%.1f") + " s; sensor 1 arrival T = " + fmt(arrSim, "%.3f") +
                 " (measured " + fmt(arrExp, "%.3f") + ")");
  return r;
}

// ----------------------------------------------------------------------------------------------
// Case 6: SPHERIC Test 2 (Kleefsman et al. 2005)

RunResult runSphericTest2(const Options& o, double dx, double endTime, const std::string& solver) {
  std::vector<std::string> ov = resolutionOverrides(o, dx, endTime);
  if (solver != "wcsph") ov.insert(ov.end(), {"solver=" + solver, "wcsph=null"});
  auto sim = load<3>(o, "spheric_test2_3d.json", ov);
  RunResult r;
  const double depth = 0.55;
  const std::string tag = fmt(100 * dx, "%g") + "cm" + (solver == "wcsph" ? "" : "_" + solver);
  r.label = "dx = " + fmt(100 * dx, "%g") + " cm" + (solver == "wcsph" ? "" : ", " + solver);
  r.resolution = depth / dx;
  r.spacing = dx;
  const Real h = static_cast<Real>(o.supportRatio * dx);
  // the sensors (the data file's header): P1-P4 on the box's face x = 0.8245, P5-P8 on its top
  // z = 0.161, at y = 0.471; the gauges on the centre line
  const double px[] = {0.8245, 0.8245, 0.8245, 0.8245, 0.8035, 0.7635, 0.7235, 0.6835};
  const double pz[] = {0.021, 0.061, 0.101, 0.141, 0.161, 0.161, 0.161, 0.161};
  const double gx[] = {0.496, 0.992, 1.488, 2.638};
  std::vector<double> t;
  std::vector<std::vector<double>> p(8), g(4), gw(4);
  CsvWriter csv(
      {"t", "P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "H1", "H2", "H3", "H4", "H1w", "H2w", "H3w", "H4w"});
  csv.comment("SPHERIC Test 2 (Kleefsman et al. 2005), sphkit " + solver + ", dx = " + fmt(dx) + " m");
  csv.comment(
      "PK = pressure at sensor K, Pa (the Shepard-interpolated SPH pressure of the fluid within h; P1-P4 on the box "
      "face "
      "x = 0.8245 at z = 0.021, 0.061, 0.101, 0.141, P5-P8 on its top z = 0.161 at x = 0.8035, 0.7635, 0.7235, 0.6835; "
      "y = 0.471); HK = water height at gauge K (x = 0.496, 0.992, 1.488, 2.638 m, y = 0.5), m, the top of the highest "
      "water on its line; HKw = the same gauge's wetted length (the length of the line in water), m");
  runSampled(*sim, 0.002, r, [&] {
    const auto& P = sim->solver().particles();
    std::vector<double> row{sim->time()};
    t.push_back(sim->time());
    for (int k = 0; k < 8; ++k) {
      p[k].push_back(probePressure<3>(P, Vec<3>(static_cast<Real>(px[k]), Real(0.471), static_cast<Real>(pz[k])), h));
      row.push_back(p[k].back());
    }
    for (int k = 0; k < 4; ++k) {
      const GaugeReadings gauge =
          probeGauge<3>(P, Vec<3>(static_cast<Real>(gx[k]), Real(0.5), 0), h, static_cast<Real>(dx));
      g[k].push_back(gauge.top);
      gw[k].push_back(gauge.wetted);
    }
    row.insert(row.end(), {g[0].back(), g[1].back(), g[2].back(), g[3].back()});
    row.insert(row.end(), {gw[0].back(), gw[1].back(), gw[2].back(), gw[3].back()});
    csv.row(row);
  });
  csv.save(caseDir(o, "spheric_test2"), "probes_" + tag + ".csv", r.csv);

  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  const Table e = readTable(dir / "data" / "spheric_test2_kleefsman2005_exp_full.csv");
  const auto& te = e.column("time_s");
  // First impact: the first time P1 reaches 1 kPa (the same rule for both; the measured rise
  // from 0.5 to 2 kPa takes 2 ms, at 0.393 - 0.395 s).
  const double arrSim = firstAtLeast(t, p[0], 1000), arrExp = firstAtLeast(te, e.column("P1_Pa"), 1000);
  addMetric(r, "p1_arrival_t", arrSim, "s",
            "first impact on the box: first t with P1 >= 1 kPa (measured: " + fmt(arrExp, "%.3f") + " s)");
  addMetric(r, "p1_arrival_dev", arrSim - arrExp, "s", "simulated - measured first impact");
  const double lo = 0.5, hi = std::min(1.5, t.back());
  for (int k = 0; k < 8; ++k) {
    const std::string name = "P" + std::to_string(k + 1);
    const double sm = meanOver(t, p[k], lo, hi), ex = meanOver(te, e.column(name + "_Pa"), lo, hi);
    if (k == 0)
      addMetric(r, "p1_post_level", sm / 1000, "kPa",
                "mean P1 over " + fmt(lo) + " <= t <= " + fmt(hi) +
                    " s, after the impact (measured: " + fmt(ex / 1000, "%.3f") + " kPa)");
    addMetric(r, "p" + std::to_string(k + 1) + "_post_dev", 100 * (sm - ex) / ex, "%",
              "relative deviation of the mean " + name + " over " + fmt(lo) + " <= t <= " + fmt(hi) + " s (measured " +
                  fmt(ex / 1000, "%.3f") + " kPa)");
  }
  addMetric(r, "p1_peak", *std::max_element(p[0].begin(), p[0].end()) / 1000, "kPa",
            "largest P1 (measured: 11.24 kPa at 0.415 s; an impact peak, sampled every 2 ms here)");
  const char* gaugeCols[] = {"H1_x0496_m", "H2_x0992_m", "H3_x1488_m", "H4_x2638_m"};
  for (int k = 0; k < 4; ++k) {
    const auto& he = e.column(gaugeCols[k]);
    double peak = 0;
    for (std::size_t i = 0; i < te.size(); ++i)
      if (te[i] <= t.back()) peak = std::max(peak, he[i]);
    const Deviation d = deviation(t, g[k], te, he, 0, t.back());
    addMetric(r, "h" + std::to_string(k + 1) + "_rms_pct", 100 * d.rms / peak, "%",
              std::string("RMS of the water height - measured at gauge H") + std::to_string(k + 1) +
                  " (x = " + fmt(gx[k]) + " m), t <= " + fmt(t.back(), "%.1f") +
                  " s, over the gauge's largest measured height " + fmt(peak, "%.3f") + " m");
    const Deviation dw = deviation(t, gw[k], te, he, 0, t.back());
    addMetric(r, "h" + std::to_string(k + 1) + "_wetted_rms_pct", 100 * dw.rms / peak, "%",
              std::string("the same for the gauge's wetted length (a sheet of splash above the water counts with "
                          "its thickness, not its height), H") +
                  std::to_string(k + 1));
  }
  const auto* base = dynamic_cast<const SolverBase<3>*>(&sim->solver());
  addMetric(r, "solid_pushbacks", base ? static_cast<double>(base->solidPushbacks()) : kNaN, "",
            "times a particle was found inside the box and put back on its surface (0 in a good run)");
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  spheric_test2 " + r.label + ": " + std::to_string(r.particles) + " particles, " +
                 std::to_string(r.steps) + " steps, " + fmt(r.wallSeconds, "%.1f") + " s; P1 first impact " +
                 fmt(arrSim, "%.3f") + " s (measured " + fmt(arrExp, "%.3f") + ")");
  return r;
}

// ----------------------------------------------------------------------------------------------
// Case 3: Poiseuille start-up (Morris, Fox & Zhu 1997)

double poiseuilleSeries(double eta, double s) {
  // u/u_max = 4 eta (1 - eta) - sum_n 32/(pi^3 (2n+1)^3) sin((2n+1) pi eta) exp(-(2n+1)^2 pi^2 s),
  // u_max = F L^2 / (8 nu): the series of the reference table's header, 200 terms as there.
  const double pi = std::numbers::pi;
  double u = 4 * eta * (1 - eta);
  if (!std::isfinite(s)) return u;
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    u -= 32 / (pi * pi * pi * k * k * k) * std::sin(k * pi * eta) * std::exp(-k * k * pi * pi * s);
  }
  return u;
}

const std::vector<double>& poiseuilleTimes() {
  // the reference table's columns (s = nu t / L^2), in time order
  static const std::vector<double> kTimes = {0.02, 0.0225, 0.045, 0.1, 0.1125, 0.2, 1.0};
  return kTimes;
}

namespace {

std::string sTag(double s) {
  return fmt(s, "%g");
}

}  // namespace

RunResult runPoiseuille(const Options& o, int layers, double endS) {
  // The scene's channel: plates at y = 0 and y = L, periodic along x (the box width).
  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  const SceneDesc base = loadSceneFile(dir / "scenes" / "poiseuille_2d.json", o.overrides);
  const double L = base.domainMax[1] - base.domainMin[1], y0 = base.domainMin[1];
  // the scene's values as written (double), for the analytic solution
  const double nu = base.number("/" + base.solver + "/viscosity"), F = base.number("/gravity/0");
  const double dx = L / layers, tScale = L * L / nu;  // t = s L^2 / nu
  const double umax = F * L * L / (8 * nu);
  auto sim = load<2>(o, "poiseuille_2d.json", resolutionOverrides(o, dx, endS * tScale));
  RunResult r;
  r.label = "L/dx = " + std::to_string(layers);
  r.resolution = layers;
  r.spacing = dx;
  const double xLen = base.domainMax[0] - base.domainMin[0];
  const int columns = static_cast<int>(std::lround(xLen / dx));

  // Layer means of vx over the columns (the particles stay on their rows in laminar flow; binned
  // by y in any case), compared with the series at the layer's mean height.
  struct Profile {
    std::vector<double> eta, u, exact;
  };
  auto profile = [&](double s) {
    const auto& P = sim->solver().particles();
    std::vector<double> sy(static_cast<std::size_t>(layers), 0), su(sy.size(), 0), n(sy.size(), 0);
    for (std::size_t i = 0; i < P.size(); ++i) {
      const auto b = static_cast<std::size_t>(
          std::clamp(static_cast<int>(std::floor((P.position[i][1] - y0) / dx)), 0, layers - 1));
      sy[b] += P.position[i][1] - y0, su[b] += P.velocity[i][0], n[b] += 1;
    }
    Profile p;
    for (std::size_t b = 0; b < sy.size(); ++b) {
      if (n[b] == 0) continue;
      p.eta.push_back(sy[b] / n[b] / L);
      p.u.push_back(su[b] / n[b] / umax);
      p.exact.push_back(poiseuilleSeries(p.eta.back(), s));
    }
    return p;
  };
  auto l2 = [](const Profile& p) {
    double e = 0, n = 0;
    for (std::size_t i = 0; i < p.u.size(); ++i)
      e += (p.u[i] - p.exact[i]) * (p.u[i] - p.exact[i]), n += p.exact[i] * p.exact[i];
    return std::sqrt(e / n);
  };

  // Step exactly onto the reference times (and every ds for the centre-line series).
  const double ds = 0.0025;
  std::vector<double> stops = poiseuilleTimes();
  for (double s = ds; s < endS + 1e-12; s += ds) stops.push_back(s);
  stops.push_back(endS);
  std::sort(stops.begin(), stops.end());
  stops.erase(std::unique(stops.begin(), stops.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              stops.end());
  stops.erase(std::remove_if(stops.begin(), stops.end(), [&](double s) { return s > endS + 1e-12; }), stops.end());

  CsvWriter series({"s", "t", "u_centre_over_umax", "u_centre_exact", "l2"});
  series.comment("Poiseuille start-up (Morris et al. 1997), sphkit, L/dx = " + std::to_string(layers) +
                 ", L = " + fmt(L) + " m, nu = " + fmt(nu) + " m^2/s, F = " + fmt(F) +
                 " m/s^2, u_max = F L^2/(8 nu) = " + fmt(umax) + " m/s");
  series.comment(
      "s = nu t / L^2; u_centre = mean vx of the two middle layers / u_max; l2 = ||u - u_exact|| / ||u_exact|| over "
      "the layers");
  std::vector<std::pair<double, Profile>> atRef;
  auto record = [&](double s) {
    const Profile p = profile(s);
    // centre: the mean of the layers nearest to eta = 1/2 (both, for an even layer count)
    double uc = 0, ec = 0;
    int nc = 0;
    for (std::size_t i = 0; i < p.eta.size(); ++i)
      if (std::abs(p.eta[i] - 0.5) < 0.5 / layers + 1e-9) uc += p.u[i], ec += p.exact[i], ++nc;
    series.row({s, s * tScale, nc ? uc / nc : kNaN, nc ? ec / nc : kNaN, s > 0 ? l2(p) : kNaN});
    for (double sr : poiseuilleTimes())
      if (std::abs(s - sr) < 1e-9) atRef.emplace_back(sr, p);
  };
  const auto t0 = std::chrono::steady_clock::now();
  record(0);
  for (double s : stops) {
    const double tStop = s * tScale;
    while (sim->time() < tStop - 1e-9 * tScale) sim->step(tStop - sim->time());
    record(s);
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = sim->stepCount();
  r.simTime = sim->time();
  r.particles = sim->particleCount();
  r.soundSpeed = soundSpeedOf(*sim);
  const fs::path cdir = caseDir(o, "poiseuille");
  const std::string tag = "_n" + std::to_string(layers);
  series.save(cdir, "centre" + tag + ".csv", r.csv);

  const Profile fin = profile(std::numeric_limits<double>::infinity());  // the final state against the steady profile
  std::vector<std::string> head{"eta"};
  for (const auto& [s, p] : atRef) head.push_back("u_s" + sTag(s)), head.push_back("exact_s" + sTag(s));
  head.push_back("u_end"), head.push_back("exact_steady");
  CsvWriter prof(head);
  prof.comment(
      "Poiseuille start-up, sphkit, L/dx = " + std::to_string(layers) + " (" + std::to_string(columns) +
      " columns): layer means of vx / u_max at s = nu t/L^2 (u_s*), the series (exact_s*), and the end state (s = " +
      fmt(endS) + ") against the steady profile 4 eta (1 - eta)");
  for (std::size_t i = 0; i < fin.eta.size(); ++i) {
    std::vector<double> row{fin.eta[i]};
    for (const auto& [s, p] : atRef) {
      row.push_back(i < p.u.size() ? p.u[i] : kNaN);
      row.push_back(i < p.exact.size() ? p.exact[i] : kNaN);
    }
    row.push_back(fin.u[i]), row.push_back(fin.exact[i]);
    prof.row(row);
  }
  prof.save(cdir, "profiles" + tag + ".csv", r.csv);

  double worst = 0;
  for (const auto& [s, p] : atRef) {
    const double e = 100 * l2(p);
    worst = std::max(worst, e);
    addMetric(r, "l2_s" + sTag(s), e, "%",
              "||u - u_exact|| / ||u_exact|| over the layers (L/dx of them) at s = nu t/L^2 = " + sTag(s));
  }
  addMetric(r, "l2_max", worst, "%", "largest of the above");
  addMetric(r, "l2_steady", 100 * l2(fin), "%",
            "the same at the end (s = " + fmt(endS) + ") against the steady profile 4 eta (1 - eta)");
  std::size_t fastest = 0;
  for (std::size_t i = 0; i < fin.eta.size(); ++i)
    if (fin.u[i] > fin.u[fastest]) fastest = i;
  addMetric(r, "umax_steady_dev", 100 * (fin.u[fastest] / fin.exact[fastest] - 1), "%",
            "fastest layer at the end relative to the steady profile at its height");
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  poiseuille " + r.label + ": " + std::to_string(r.particles) + " particles, " + std::to_string(r.steps) +
                 " steps, " + fmt(r.wallSeconds, "%.1f") + " s; L2 error max " + fmt(worst, "%.2f") + " %, steady " +
                 fmt(100 * l2(fin), "%.2f") + " %");
  return r;
}

// ----------------------------------------------------------------------------------------------
// Case 4: Taylor-Green vortex 2D

RunResult runTaylorGreen(const Options& o, int n, double endTime, double supportRatio, double fitFrom, double fitTo) {
  const fs::path dir = o.validationDir.empty() ? defaultValidationDir() : o.validationDir;
  const std::string scene = "taylor_green_2d.json";
  // The kernel support as a multiple of the spacing: supportRatio, or the scene's
  // (support_radius / particle_spacing); n sets the spacing.
  const SceneDesc base = loadSceneFile(dir / "scenes" / scene, o.overrides);
  const double L = base.domainMax[0] - base.domainMin[0];
  const double ratio = supportRatio > 0 ? supportRatio : base.number("/kernel/support_radius") / base.particleSpacing;
  const double dx = L / n;
  const double U = 1;  // the velocity scale of the initial field (set below)
  auto sim = load<2>(o, scene,
                     {"particle_spacing=" + fmt(dx, "%.17g"), "kernel.support_radius=" + fmt(ratio * dx, "%.17g"),
                      "time.end=" + fmt(endTime, "%.17g")});
  const double nu = paramOf(*sim, "viscosity");
  const double rho0 = sim->solver().common().restDensity;
  const double b = -8 * std::numbers::pi * std::numbers::pi * nu / (L * L);
  const double k = 2 * std::numbers::pi / L;
  RunResult r;
  r.label = "N = " + std::to_string(n) + ", h = " + fmt(ratio, "%g") + " dx";
  r.resolution = n;
  r.spacing = dx;

  // Initial state: the analytic velocity at the particles, and (with the continuity density,
  // where density is state) the density the equation of state needs for the analytic pressure
  // p = -(rho0 U^2/4)(cos 2kx + cos 2ky). Summation recomputes the density every step, so there
  // the flow starts at p = 0 (the pressure field forms within a few acoustic times).
  auto& P = sim->solver().particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double x = P.position[i][0] - base.domainMin[0], y = P.position[i][1] - base.domainMin[1];
    P.velocity[i] = Vec<2>(static_cast<Real>(-U * std::cos(k * x) * std::sin(k * y)),
                           static_cast<Real>(U * std::sin(k * x) * std::cos(k * y)));
  }
  sim->solver().initialize();
  const bool continuity = choiceOf(*sim, "density") == "continuity";
  if (continuity)
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double x = P.position[i][0] - base.domainMin[0], y = P.position[i][1] - base.domainMin[1];
      const double p = -rho0 * U * U / 4 * (std::cos(2 * k * x) + std::cos(2 * k * y));
      P.density[i] = sim->solver().densityForPressure(static_cast<Real>(p));
    }

  std::vector<double> T, umax, amp, ke;
  CsvWriter csv({"t", "umax_over_U", "mode_over_U", "ke_over_ke0", "exact_umax", "exact_ke", "noise_over_mode",
                 "max_density_dev"});
  csv.comment("Taylor-Green vortex 2D, sphkit, " + std::to_string(n) + "^2 particles, kernel support " +
              fmt(ratio, "%g") + " dx, L = " + fmt(L) + ", U = " + fmt(U) + ", nu = " + fmt(nu) +
              " (Re = " + fmt(U * L / nu) + "), c0 = " + fmt(soundSpeedOf(*sim)));
  csv.comment(
      "umax = max |v| over the particles; mode = amplitude of the Taylor-Green mode in the velocity field "
      "(mass-weighted "
      "projection); ke = kinetic energy; exact: exp(b t), exp(2 b t), b = -8 pi^2 nu / L^2; noise = RMS of the "
      "velocity "
      "left after subtracting the mode / mode amplitude; max_density_dev = max |rho - rho0| / rho0");
  double ke0 = 0;
  runSampled(*sim, 0.01, r, [&] {
    const auto& Q = sim->solver().particles();
    double vmax = 0, e = 0, m = 0, proj = 0, dmax = 0;
    for (std::size_t i = 0; i < Q.size(); ++i) {
      const double x = Q.position[i][0] - base.domainMin[0], y = Q.position[i][1] - base.domainMin[1];
      const double vx = Q.velocity[i][0], vy = Q.velocity[i][1];
      const double v2 = vx * vx + vy * vy;
      vmax = std::max(vmax, std::sqrt(v2));
      e += 0.5 * Q.mass[i] * v2, m += Q.mass[i];
      // the mode (-cos kx sin ky, sin kx cos ky) has mean square 1/2 over the box
      proj += Q.mass[i] * (vx * -std::cos(k * x) * std::sin(k * y) + vy * std::sin(k * x) * std::cos(k * y));
      dmax = std::max(dmax, std::abs(Q.density[i] - rho0) / rho0);
    }
    const double A = 2 * proj / m;
    double noise = 0;
    for (std::size_t i = 0; i < Q.size(); ++i) {
      const double x = Q.position[i][0] - base.domainMin[0], y = Q.position[i][1] - base.domainMin[1];
      const double dvx = Q.velocity[i][0] - A * -std::cos(k * x) * std::sin(k * y);
      const double dvy = Q.velocity[i][1] - A * std::sin(k * x) * std::cos(k * y);
      noise += Q.mass[i] * (dvx * dvx + dvy * dvy);
    }
    if (T.empty()) ke0 = e;
    const double t = sim->time();
    T.push_back(t), umax.push_back(vmax / U), amp.push_back(A / U), ke.push_back(e / ke0);
    csv.row(
        {t, vmax / U, A / U, e / ke0, std::exp(b * t), std::exp(2 * b * t), std::sqrt(noise / m) / std::abs(A), dmax});
  });
  csv.save(caseDir(o, "taylor_green"), "decay_n" + std::to_string(n) + "_h" + fmt(ratio, "%g") + ".csv", r.csv);

  std::vector<double> lu(T.size()), la(T.size()), lk(T.size());
  for (std::size_t i = 0; i < T.size(); ++i)
    lu[i] = std::log(umax[i]), la[i] = std::log(amp[i]), lk[i] = std::log(ke[i]);
  const double hi = std::min(fitTo, T.back());
  const std::string range = fmt(fitFrom, "%g") + " <= t <= " + fmt(hi, "%g");
  const double bu = fitSlope(T, lu, fitFrom, hi), ba = fitSlope(T, la, fitFrom, hi),
               bk = fitSlope(T, lk, fitFrom, hi) / 2;
  addMetric(r, "decay_umax_dev", 100 * (bu / b - 1), "%",
            "decay rate of max|v| (least squares of log umax over " + range +
                ") relative to b = -8 pi^2 nu / L^2 = " + fmt(b, "%.4g"));
  addMetric(r, "decay_ke_dev", 100 * (bk / b - 1), "%",
            "decay rate of the kinetic energy (half the slope of log E_k over the same range) relative to b");
  addMetric(r, "decay_mode_dev", 100 * (ba / b - 1), "%",
            "decay rate of the Taylor-Green mode's amplitude (projection of the velocity field) relative to b");
  double maxRel = 0, maxRelMode = 0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    maxRel = std::max(maxRel, std::abs(umax[i] / std::exp(b * T[i]) - 1));
    maxRelMode = std::max(maxRelMode, std::abs(amp[i] / std::exp(b * T[i]) - 1));
  }
  addMetric(r, "umax_max_rel", 100 * maxRel, "%",
            "max over t <= " + fmt(T.back(), "%g") + " of |umax - U exp(b t)| / (U exp(b t))");
  addMetric(r, "umax_end_ratio", umax.back() / std::exp(b * T.back()), "", "umax / (U exp(b t)) at the end");
  addMetric(r, "mode_max_rel", 100 * maxRelMode, "%", "max of |A - U exp(b t)| / (U exp(b t)), A the mode amplitude");
  addMetric(r, "ke_end_ratio", ke.back() / std::exp(2 * b * T.back()), "", "E_k / (E_k0 exp(2 b t)) at the end");
  addMetric(r, "max_compression", 100 * sim->counters().maxCompression, "%",
            "largest (rho - rho0)/rho0 during the run");
  logLine(o, "  taylor_green " + r.label + ": " + std::to_string(r.particles) + " particles, " +
                 std::to_string(r.steps) + " steps, " + fmt(r.wallSeconds, "%.1f") + " s; decay rate of umax " +
                 fmt(100 * (bu / b - 1), "%+.2f") + " %, of E_k " + fmt(100 * (bk / b - 1), "%+.2f") +
                 " %; umax/exact at the end " + fmt(umax.back() / std::exp(b * T.back()), "%.3f"));
  return r;
}

// ----------------------------------------------------------------------------------------------
// The case table

namespace {

std::vector<int> pick(const Options& o, std::vector<int> low, std::vector<int> high) {
  return o.resolution == Resolution::Low ? low : high;
}

}  // namespace

const std::vector<CaseInfo>& cases() {
  static const std::vector<CaseInfo> kCases = {
      {"dam_break", "Dam break 2D against Martin & Moyce (1952), n^2 = 2",
       [](const Options& o) {
         CaseResult c{"dam_break", "Dam break 2D against Martin & Moyce (1952), n^2 = 2", {}, {}};
         for (int n : pick(o, {20, 40}, {20, 40, 80})) c.runs.push_back(runMartinMoyce(o, n, 7.2));
         return c;
       }},
      {"hydrostatic_2d", "Hydrostatic tank 2D",
       [](const Options& o) {
         CaseResult c{"hydrostatic_2d", "Hydrostatic tank 2D", {}, {}};
         for (int n : pick(o, {20, 40}, {20, 40, 60})) c.runs.push_back(runHydrostatic(o, 2, n, 3.0));
         if (o.schemeRuns)
           for (int n : pick(o, {40}, {40, 60})) c.runs.push_back(runHydrostatic(o, 2, n, 3.0, Scheme::Summation));
         return c;
       }},
      {"hydrostatic_3d", "Hydrostatic tank 3D",
       [](const Options& o) {
         CaseResult c{"hydrostatic_3d", "Hydrostatic tank 3D", {}, {}};
         for (int n : pick(o, {10}, {10, 15})) c.runs.push_back(runHydrostatic(o, 3, n, 3.0));
         if (o.schemeRuns)
           for (int n : pick(o, {10}, {15})) c.runs.push_back(runHydrostatic(o, 3, n, 3.0, Scheme::Summation));
         return c;
       }},
      {"lobovsky", "Dam break 2D against Lobovsky et al. (2014), H = 0.3 m",
       [](const Options& o) {
         CaseResult c{"lobovsky", "Dam break 2D against Lobovsky et al. (2014), H = 0.3 m", {}, {}};
         for (int n : pick(o, {20}, {20, 40})) c.runs.push_back(runLobovsky(o, n, 8.0));
         if (o.schemeRuns)
           for (int n : pick(o, {20}, {40})) c.runs.push_back(runLobovsky(o, n, 8.0, Scheme::Summation));
         return c;
       }},
      {"spheric_test2", "SPHERIC Test 2: 3D dam break onto a box (Kleefsman et al. 2005)",
       [](const Options& o) {
         CaseResult c{"spheric_test2", "SPHERIC Test 2: 3D dam break onto a box (Kleefsman et al. 2005)", {}, {}};
         // Every solver at dx = 4 cm (9,750 particles; on 2 cores WCSPH about 2 min, DFSPH 20 s, PBF
         // 1 min) and, at high resolution, at 2.5 cm (43,120; WCSPH about 11 min, DFSPH 3, PBF 8):
         // the issue asks what each solver reaches at two resolutions. WCSPH also at the scene's own
         // 2 cm (82,350 particles, about 17 min), what `sphkit run scenes/spheric_test2_3d.json`
         // gives; its finest run comes last and heads the report's table.
         c.runs.push_back(runSphericTest2(o, 0.04, 6.0));
         for (const char* solver : {"dfsph", "pbf"}) c.runs.push_back(runSphericTest2(o, 0.04, 6.0, solver));
         if (o.resolution == Resolution::High) {
           for (const char* solver : {"dfsph", "pbf"}) c.runs.push_back(runSphericTest2(o, 0.025, 6.0, solver));
           c.runs.push_back(runSphericTest2(o, 0.025, 6.0));
           c.runs.push_back(runSphericTest2(o, 0.02, 6.0));
         }
         return c;
       }},
      {"poiseuille", "Poiseuille start-up 2D (Morris, Fox & Zhu 1997)",
       [](const Options& o) {
         CaseResult c{"poiseuille", "Poiseuille start-up 2D (Morris, Fox & Zhu 1997)", {}, {}};
         for (int n : pick(o, {20, 40}, {20, 40, 80})) c.runs.push_back(runPoiseuille(o, n, 1.0));
         return c;
       }},
      {"taylor_green", "Taylor-Green vortex 2D, Re = 100",
       [](const Options& o) {
         CaseResult c{"taylor_green", "Taylor-Green vortex 2D, Re = 100", {}, {}};
         // the scene's support (10 dx), and 4 dx, the usual delta-SPH set-up (h/dx = 2, support 2h),
         // for comparison
         const std::vector<std::pair<int, double>> low{{100, 4}, {100, 10}},
             high{{100, 4}, {200, 4}, {100, 10}, {200, 10}};
         for (auto [n, ratio] : o.resolution == Resolution::Low ? low : high)
           c.runs.push_back(runTaylorGreen(o, n, 1.0, ratio));
         return c;
       }},
  };
  return kCases;
}

void writeSummary(const Options& o, const std::vector<CaseResult>& results, const std::string& command) {
  if (o.outDir.empty()) return;
  nlohmann::json j;
  j["command"] = command;
  j["resolution"] = o.resolution == Resolution::Low ? "low" : "high";
  j["threads"] = numThreads();
  j["overrides"] = o.overrides;
  {  // when the run's results were written: the report's sections name it (validation/report.py)
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &utc);
    j["date"] = date;
  }
  j["cases"] = nlohmann::json::array();
  for (const auto& c : results) {
    nlohmann::json jc{{"name", c.name}, {"title", c.title}, {"notes", c.notes}, {"runs", nlohmann::json::array()}};
    for (const auto& r : c.runs) {
      nlohmann::json jr{{"label", r.label},
                        {"resolution", r.resolution},
                        {"spacing", r.spacing},
                        {"particles", r.particles},
                        {"steps", r.steps},
                        {"sim_time", r.simTime},
                        {"wall_time_s", r.wallSeconds},
                        {"sound_speed", r.soundSpeed},
                        {"csv", r.csv}};
      jr["metrics"] = nlohmann::json::array();
      for (const auto& m : r.metrics)
        jr["metrics"].push_back({{"key", m.key},
                                 {"value", std::isfinite(m.value) ? nlohmann::json(m.value) : nlohmann::json()},
                                 {"unit", m.unit},
                                 {"what", m.what}});
      jc["runs"].push_back(jr);
    }
    j["cases"].push_back(jc);
  }
  fs::create_directories(o.outDir);
  writeFileAtomic(o.outDir / "summary.json", j.dump(2) + "\n");
}

}  // namespace sph::validation
