#include "sph/scene/scene_loader.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "sph/math/vec.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {

using nlohmann::json;

namespace {

#include "default_scene.inc"  // kDefaultSceneJson: scenes/dam_break_2d.json, embedded by CMake

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case json::value_t::string: return "string " + v.dump();
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "number " + v.dump();
  }
}

/// A numeric rule: lo < x (open) or lo <= x, and x < hi or x <= hi.
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool loOpen = false, hiOpen = false;
  std::string text;  ///< "> 0", "in (0, 1]"
  bool ok(double x) const {
    if (!std::isfinite(x)) return false;
    if (loOpen ? !(x > lo) : !(x >= lo)) return false;
    if (hiOpen ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
};
const Range kAny{-INFINITY, INFINITY, false, false, "finite"};
const Range kPositive{0, INFINITY, true, false, "> 0"};
const Range kNonNegative{0, INFINITY, false, false, ">= 0"};
Range closed(double lo, double hi) { return {lo, hi, false, false, "in [" + fmt(lo) + ", " + fmt(hi) + "]"}; }
Range leftOpen(double lo, double hi) { return {lo, hi, true, false, "in (" + fmt(lo) + ", " + fmt(hi) + "]"}; }

class Problems {
 public:
  void add(const std::string& path, const std::string& msg) { list.push_back((path.empty() ? "/" : path) + ": " + msg); }
  std::vector<std::string> list;
};

/// Reads the keys of one JSON object, checking types and ranges; finish() reports the keys
/// that were never asked for as unknown.
class Obj {
 public:
  Obj(Problems& p, const json* j, std::string path) : p_(p), j_(j), path_(std::move(path)) {
    if (j_ && !j_->is_object()) {
      p_.add(path_, "must be an object, got " + describe(*j_));
      j_ = nullptr;
    }
  }
  ~Obj() { finish(); }
  Obj(const Obj&) = delete;
  Obj& operator=(const Obj&) = delete;

  std::string path(const std::string& key) const { return path_ + "/" + key; }
  const json* get(const std::string& key) {
    used_.insert(key);
    if (!j_) return nullptr;
    auto it = j_->find(key);
    return it == j_->end() ? nullptr : &*it;
  }
  bool has(const std::string& key) const { return j_ && j_->contains(key); }

  double number(const std::string& key, double def, const Range& r, bool required = false) {
    const json* v = get(key);
    if (!v) {
      if (required && j_) p_.add(path(key), "is required (a number " + r.text + ")");
      return def;
    }
    if (!v->is_number()) {
      p_.add(path(key), "must be a number, got " + describe(*v));
      return def;
    }
    const double x = v->get<double>();
    if (!r.ok(x)) p_.add(path(key), "must be " + r.text + ", got " + fmt(x));
    return x;
  }
  int integer(const std::string& key, int def, int lo, int hi) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_number_integer()) {
      p_.add(path(key), "must be an integer, got " + describe(*v));
      return def;
    }
    const auto x = v->get<long long>();
    if (x < lo || x > hi) p_.add(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(x));
    return static_cast<int>(std::clamp<long long>(x, lo, hi));
  }
  bool boolean(const std::string& key, bool def) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_boolean()) {
      p_.add(path(key), "must be true or false, got " + describe(*v));
      return def;
    }
    return v->get<bool>();
  }
  std::string string(const std::string& key, const std::string& def, const std::vector<std::string>& allowed = {}) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_string()) {
      p_.add(path(key), "must be a string, got " + describe(*v));
      return def;
    }
    std::string s = v->get<std::string>();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      p_.add(path(key), "must be one of " + list + ", got \"" + s + "\"");
    }
    return s;
  }
  /// An array of exactly `dim` numbers, each in r.
  Vec3d vec(const std::string& key, int dim, const Vec3d& def, const Range& r, bool required = false) {
    const json* v = get(key);
    if (!v) {
      if (required && j_) p_.add(path(key), "is required (an array of " + std::to_string(dim) + " numbers)");
      return def;
    }
    if (!v->is_array() || v->size() != static_cast<std::size_t>(dim)) {
      p_.add(path(key), "must be an array of " + std::to_string(dim) + " numbers (dimension " + std::to_string(dim) +
                            "), got " + (v->is_array() ? std::to_string(v->size()) + " elements" : describe(*v)));
      return def;
    }
    Vec3d out{};
    for (int k = 0; k < dim; ++k) {
      const json& e = (*v)[static_cast<std::size_t>(k)];
      const std::string ep = path(key) + "/" + std::to_string(k);
      if (!e.is_number()) {
        p_.add(ep, "must be a number, got " + describe(e));
        continue;
      }
      out[static_cast<std::size_t>(k)] = e.get<double>();
      if (!r.ok(out[static_cast<std::size_t>(k)])) p_.add(ep, "must be " + r.text + ", got " + fmt(out[static_cast<std::size_t>(k)]));
    }
    return out;
  }
  /// An array (possibly absent: empty); calls f(element, path) for each.
  template <class F>
  void array(const std::string& key, F&& f) {
    const json* v = get(key);
    if (!v) return;
    if (!v->is_array()) {
      p_.add(path(key), "must be an array, got " + describe(*v));
      return;
    }
    for (std::size_t i = 0; i < v->size(); ++i) f((*v)[i], path(key) + "/" + std::to_string(i));
  }

  void finish() {
    if (done_) return;
    done_ = true;
    if (!j_) return;
    for (auto it = j_->begin(); it != j_->end(); ++it)
      if (!used_.count(it.key())) p_.add(path(it.key()), "unknown key");
  }

 private:
  Problems& p_;
  const json* j_;
  std::string path_;
  std::set<std::string> used_;
  bool done_ = false;
};

json vecJson(const Vec3d& v, int dim) {
  json a = json::array();
  for (int k = 0; k < dim; ++k) a.push_back(v[static_cast<std::size_t>(k)]);
  return a;
}

bool inside(const Vec3d& x, const SceneDesc& s, double tol) {
  for (int k = 0; k < s.dimension; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (x[u] < s.domainMin[u] - tol || x[u] > s.domainMax[u] + tol) return false;
  }
  return true;
}

std::string vecText(const Vec3d& v, int dim) { return vecJson(v, dim).dump(); }

/// Applies one `a.b.0.c=value` override to the document.
void applyOverride(json& doc, const std::string& ov, Problems& p) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) {
    p.add("--set " + ov, "must be key.path=value");
    return;
  }
  const std::string key = ov.substr(0, eq), text = ov.substr(eq + 1);
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;  // not JSON: a plain string
  json* cur = &doc;
  std::string path;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) {
      p.add("--set " + key, "empty part in the key path");
      return;
    }
    path += "/" + part;
    json* next = nullptr;
    if (cur->is_array()) {
      char* end = nullptr;
      const unsigned long idx = std::strtoul(part.c_str(), &end, 10);
      if (!end || *end || idx >= cur->size()) {
        p.add("--set " + key, path + " is not an index of the array (size " + std::to_string(cur->size()) + ")");
        return;
      }
      next = &(*cur)[idx];
    } else if (cur->is_object() || cur->is_null()) {
      next = &(*cur)[part];
    } else {
      p.add("--set " + key, path.substr(0, path.rfind('/')) + " is " + describe(*cur) + ", not an object or array");
      return;
    }
    if (dot == std::string::npos) {
      *next = value;
      return;
    }
    cur = next;
    start = dot + 1;
  }
}

template <int D>
std::vector<std::string> solverParamProblems(const SceneDesc& s);

}  // namespace

SceneError::SceneError(std::string what, std::vector<std::string> problems_)
    : std::runtime_error([&] {
        std::string m = std::move(what);
        for (const auto& p : problems_) m += "\n  " + p;
        return m;
      }()),
      problems(std::move(problems_)) {}

std::string_view defaultSceneText() { return kDefaultSceneJson; }

SceneDesc parseScene(std::string_view text, const std::string& source, const std::vector<std::string>& overrides,
                     const std::string& defaultName) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end(), nullptr, true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the error; turn it into a line and column.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw SceneError(source + ": not valid JSON: line " + std::to_string(line) + ", column " + std::to_string(col) + ": " +
                     (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number too large for a double
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw SceneError(source + ": not valid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
  Problems p;
  for (const auto& ov : overrides) applyOverride(doc, ov, p);
  if (!p.list.empty()) throw SceneError(source + ": bad --set:", p.list);

  SceneDesc s;
  bool domainOk = true;
  std::vector<bool> fluidOk;  // the block's own keys were fine: check its geometry
  {
    Obj root(p, &doc, "");
    if (!doc.is_object()) throw SceneError(source + ": invalid scene:", p.list);
    s.name = root.string("name", defaultName);
    if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos || s.name == "." || s.name == "..")
      p.add("/name", "must be a non-empty name without '/', got \"" + s.name + "\"");
    s.description = root.string("description", "");
    {
      const json* dj = root.get("dimension");
      if (!dj) p.add("/dimension", "is required (2 or 3)");
      else if (!dj->is_number_integer() || (dj->get<long long>() != 2 && dj->get<long long>() != 3))
        p.add("/dimension", "must be 2 or 3, got " + describe(*dj));
      else s.dimension = dj->get<int>();
    }
    const int dim = s.dimension;
    {
      const json* dom = root.get("domain");
      if (!dom) p.add("/domain", "is required (an object with min and max)");
      const std::size_t before = p.list.size();
      Obj o(p, dom, "/domain");
      s.domainMin = o.vec("min", dim, {}, kAny, dom != nullptr);
      s.domainMax = o.vec("max", dim, {}, kAny, dom != nullptr);
      for (int k = 0; k < dim; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (std::isfinite(s.domainMin[u]) && std::isfinite(s.domainMax[u]) && o.has("min") && o.has("max") &&
            !(s.domainMax[u] > s.domainMin[u]))
          p.add("/domain/max/" + std::to_string(k), "must be > /domain/min/" + std::to_string(k) + " (" +
                                                         fmt(s.domainMin[u]) + "), got " + fmt(s.domainMax[u]));
      }
      domainOk = p.list.size() == before;
    }
    s.particleSpacing = root.number("particle_spacing", 0, kPositive, true);
    {
      Vec3d g{};
      g[static_cast<std::size_t>(dim - 1)] = -9.81;
      s.gravity = root.vec("gravity", dim, g, kAny);
    }
    const double dx = s.particleSpacing > 0 && std::isfinite(s.particleSpacing) ? s.particleSpacing : 0;

    root.array("fluids", [&](const json& f, const std::string& fp) {
      const std::size_t before = p.list.size();
      Obj o(p, &f, fp);
      FluidBlockDesc b;
      const std::string shape = o.string("shape", "box", {"box", dim == 2 ? "disc" : "sphere"});
      b.shape = shape == "box" ? FluidBlockDesc::Shape::Box : FluidBlockDesc::Shape::Sphere;
      if (b.shape == FluidBlockDesc::Shape::Box) {
        b.min = o.vec("min", dim, {}, kAny, true);
        b.max = o.vec("max", dim, {}, kAny, true);
      } else {
        b.center = o.vec("center", dim, {}, kAny, true);
        b.radius = o.number("radius", 0, kPositive, true);
      }
      b.spacing = o.number("spacing", dx, kPositive);
      b.restDensity = o.number("rest_density", 1000, kPositive);
      b.velocity = o.vec("velocity", dim, {}, kAny);
      s.fluids.push_back(b);
      fluidOk.push_back(p.list.size() == before);
    });
    root.array("emitters", [&](const json& f, const std::string& fp) {
      Obj o(p, &f, fp);
      EmitterDesc e;
      e.position = o.vec("position", dim, {}, kAny, true);
      Vec3d up{};
      up[static_cast<std::size_t>(dim - 1)] = 1;
      e.direction = o.vec("direction", dim, up, kAny);
      e.speed = o.number("speed", 0, kPositive, true);
      e.radius = o.number("radius", 0, kPositive, true);
      e.rate = o.number("rate", 0, kNonNegative);
      e.start = o.number("start", 0, kNonNegative);
      e.stop = o.number("stop", INFINITY, kPositive);
      if (!o.has("stop")) e.stop = INFINITY;
      s.emitters.push_back(e);
    });
    root.array("sinks", [&](const json& f, const std::string& fp) {
      Obj o(p, &f, fp);
      SinkDesc k;
      k.min = o.vec("min", dim, {}, kAny, true);
      k.max = o.vec("max", dim, {}, kAny, true);
      s.sinks.push_back(k);
    });
    {
      Obj o(p, root.get("probes"), "/probes");
      s.probeInterval = o.number("interval", 0, kNonNegative);
      o.array("points", [&](const json& f, const std::string& fp) {
        Obj q(p, &f, fp);
        ProbeDesc d;
        d.name = q.string("name", "probe" + std::to_string(s.probes.size()));
        d.kind = q.string("type", "pressure", {"pressure", "water_height"}) == "water_height" ? ProbeDesc::Kind::WaterHeight
                                                                                             : ProbeDesc::Kind::Pressure;
        d.position = q.vec("position", dim, {}, kAny, true);
        s.probes.push_back(d);
      });
    }

    s.hydrostaticStart = root.string("initial_pressure", "none", {"none", "hydrostatic"}) == "hydrostatic";
    s.solver = root.string("solver", "wcsph", {"wcsph"});
    const bool is3 = dim == 3;
    const WcsphParams<2> d2{};
    const WcsphParams<3> d3{};
#define SPH_DEFAULT(field) (is3 ? static_cast<double>(d3.field) : static_cast<double>(d2.field))
    {
      Obj o(p, root.get("wcsph"), "/wcsph");
      const std::string eos = o.string("equation_of_state",
                                       (is3 ? d3.equationOfState : d2.equationOfState) == EquationOfState::Tait ? "tait" : "linear",
                                       {"linear", "tait"});
      s.taitEquation = eos == "tait";
      s.stiffness = o.number("stiffness", SPH_DEFAULT(stiffness), {0, INFINITY, false, false, ">= 0 (0: automatic)"});
      s.taitExponent = o.number("tait_exponent", SPH_DEFAULT(taitExponent), {1, INFINITY, false, false, ">= 1"});
      s.viscosity = o.number("viscosity", SPH_DEFAULT(viscosity), kNonNegative);
      s.alpha = o.number("alpha", SPH_DEFAULT(alpha), kNonNegative);
      s.beta = o.number("beta", SPH_DEFAULT(beta), kNonNegative);
      s.epsilon = o.number("epsilon", SPH_DEFAULT(epsilon), kPositive);
      s.clampNegativePressure = o.boolean("clamp_negative_pressure", is3 ? d3.clampNegativePressure : d2.clampNegativePressure);
      s.continuityDensity = o.string("density", "summation", {"summation", "continuity"}) == "continuity";
      s.densityDiffusion = o.number("density_diffusion", SPH_DEFAULT(densityDiffusion), kNonNegative);
      if (s.densityDiffusion > 0 && !s.continuityDensity)
        p.add(o.path("density_diffusion"), "needs /wcsph/density = \"continuity\" (delta-SPH diffuses the integrated density), got " +
                                               fmt(s.densityDiffusion) + " with \"summation\"");
      s.backgroundPressure = o.number("background_pressure", SPH_DEFAULT(backgroundPressure), kNonNegative);
      s.reorderInterval = o.integer("reorder_interval", is3 ? d3.reorderInterval : d2.reorderInterval, 0, 1 << 30);
      s.checkFinite = o.boolean("check_finite", is3 ? d3.checkFinite : d2.checkFinite);
    }
    {
      Obj o(p, root.get("kernel"), "/kernel");
      s.kernel = o.string("type", "cubic_spline", {"cubic_spline", "wendland_c2"});
      s.supportRadius = o.number("support_radius", 2 * dx, kPositive);
      if (dx > 0 && std::isfinite(s.supportRadius) && s.supportRadius > 0 && !(s.supportRadius > dx))
        p.add("/kernel/support_radius", "must be > /particle_spacing (" + fmt(dx) + "; 2 x spacing is usual), got " +
                                            fmt(s.supportRadius));
    }
    {
      Obj o(p, root.get("boundary"), "/boundary");
      o.string("type", "box", {"box"});
      s.restitution = o.number("restitution", 0.5, closed(0, 1));
      s.ghostWalls = o.boolean("ghost_walls", BoxBoundaryParams<2>{}.ghostWalls);
      s.noSlip = o.string("wall", "free_slip", {"free_slip", "no_slip"}) == "no_slip";
      if (const json* pj = o.get("periodic")) {
        if (!pj->is_array() || pj->size() != static_cast<std::size_t>(dim)) {
          p.add(o.path("periodic"), "must be an array of " + std::to_string(dim) + " booleans (one per axis), got " +
                                        (pj->is_array() ? std::to_string(pj->size()) + " elements" : describe(*pj)));
        } else {
          for (int k = 0; k < dim; ++k) {
            const json& e = (*pj)[static_cast<std::size_t>(k)];
            if (!e.is_boolean()) p.add(o.path("periodic") + "/" + std::to_string(k), "must be true or false, got " + describe(e));
            else s.periodic[static_cast<std::size_t>(k)] = e.get<bool>();
          }
        }
      }
    }
    {
      Obj o(p, root.get("time"), "/time");
      s.endTime = o.number("end", 1, kPositive);
      s.fixedTimeStep = o.number("fixed_dt", SPH_DEFAULT(fixedTimeStep), {0, INFINITY, false, false, ">= 0 (0: adaptive)"});
      s.cflFactor = o.number("cfl_factor", SPH_DEFAULT(cflFactor), leftOpen(0, 1));
      s.maxTimeStep = o.number("max_dt", SPH_DEFAULT(maxTimeStep), kPositive);
    }
    {
      Obj o(p, root.get("output"), "/output");
      s.fps = o.number("fps", 30, kNonNegative);
      s.formats = {"vtk"};
      if (const json* fj = o.get("formats")) {
        s.formats.clear();
        if (!fj->is_array()) {
          p.add("/output/formats", "must be an array of \"vtk\", \"ply\", \"csv\", got " + describe(*fj));
        } else {
          for (std::size_t i = 0; i < fj->size(); ++i) {
            const json& e = (*fj)[i];
            const std::string ep = "/output/formats/" + std::to_string(i);
            if (!e.is_string() || (e != "vtk" && e != "ply" && e != "csv"))
              p.add(ep, "must be one of \"vtk\", \"ply\", \"csv\", got " + describe(e));
            else if (std::find(s.formats.begin(), s.formats.end(), e.get<std::string>()) == s.formats.end())
              s.formats.push_back(e.get<std::string>());
          }
        }
      }
      s.outputFolder = o.string("folder", "");
    }
#undef SPH_DEFAULT
  }

  // Geometry, once the values themselves are known to be sane.
  const int dim = s.dimension;
  const double dx = s.particleSpacing;
  const double tol = 1e-9 * (1 + std::abs(s.domainMax[0] - s.domainMin[0]));
  if (s.fluids.empty() && s.emitters.empty()) p.add("/fluids", "no fluid: the scene has no fluid blocks and no emitters");
  double rho0 = 0;
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    const auto& b = s.fluids[i];
    const std::string fp = "/fluids/" + std::to_string(i);
    if (!fluidOk[i]) continue;
    if (i == 0) rho0 = b.restDensity;
    else if (b.restDensity != rho0)
      p.add(fp + "/rest_density", "must equal /fluids/0/rest_density (" + fmt(rho0) +
                                      "): the WCSPH solver has one fluid, got " + fmt(b.restDensity));
    if (b.shape == FluidBlockDesc::Shape::Box) {
      bool ordered = true;
      for (int k = 0; k < dim; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (!(b.max[u] > b.min[u])) {
          ordered = false;
          p.add(fp + "/max/" + std::to_string(k), "must be > " + fp + "/min/" + std::to_string(k) + " (" + fmt(b.min[u]) +
                                                      "), got " + fmt(b.max[u]));
        }
      }
      if (ordered && domainOk && (!inside(b.min, s, tol) || !inside(b.max, s, tol)))
        p.add(fp, "fluid outside the domain: box " + vecText(b.min, dim) + " .. " + vecText(b.max, dim) +
                      " is not inside the domain " + vecText(s.domainMin, dim) + " .. " + vecText(s.domainMax, dim));
    } else {
      Vec3d lo = b.center, hi = b.center;
      for (int k = 0; k < dim; ++k) lo[static_cast<std::size_t>(k)] -= b.radius, hi[static_cast<std::size_t>(k)] += b.radius;
      if (b.radius > 0 && domainOk && (!inside(lo, s, tol) || !inside(hi, s, tol)))
        p.add(fp, "fluid outside the domain: " + std::string(dim == 2 ? "disc" : "sphere") + " at " + vecText(b.center, dim) +
                      " of radius " + fmt(b.radius) + " is not inside the domain " + vecText(s.domainMin, dim) + " .. " +
                      vecText(s.domainMax, dim));
    }
  }
  for (std::size_t i = 0; i < s.emitters.size(); ++i) {
    auto& e = s.emitters[i];
    const std::string ep = "/emitters/" + std::to_string(i);
    double len = 0;
    for (int k = 0; k < dim; ++k) len += e.direction[static_cast<std::size_t>(k)] * e.direction[static_cast<std::size_t>(k)];
    len = std::sqrt(len);
    if (!(len > 0) || !std::isfinite(len)) p.add(ep + "/direction", "must be a non-zero vector, got " + vecText(e.direction, dim));
    else for (int k = 0; k < dim; ++k) e.direction[static_cast<std::size_t>(k)] /= len;
    if (domainOk && !inside(e.position, s, tol)) p.add(ep + "/position", "must be inside the domain, got " + vecText(e.position, dim));
    if (std::isfinite(e.start) && !(e.stop > e.start)) p.add(ep + "/stop", "must be > start (" + fmt(e.start) + "), got " + fmt(e.stop));
  }
  for (std::size_t i = 0; i < s.sinks.size(); ++i) {
    const auto& k = s.sinks[i];
    for (int a = 0; a < dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      if (!(k.max[u] > k.min[u]))
        p.add("/sinks/" + std::to_string(i) + "/max/" + std::to_string(a),
              "must be > /sinks/" + std::to_string(i) + "/min/" + std::to_string(a) + " (" + fmt(k.min[u]) + "), got " + fmt(k.max[u]));
    }
  }
  if (std::isfinite(s.fps) && std::isfinite(s.endTime) && s.fps * s.endTime > 1e6)
    p.add("/output/fps", "gives " + fmt(std::floor(s.fps * s.endTime) + 1) + " frames over /time/end = " + fmt(s.endTime) +
                             " s, more than 1000000; lower it (the frame times also shorten the steps)");
  for (std::size_t i = 0; i < s.probes.size(); ++i) {
    const auto& q = s.probes[i];
    const std::string qp = "/probes/points/" + std::to_string(i);
    if (domainOk && !inside(q.position, s, tol)) p.add(qp + "/position", "outside the domain, got " + vecText(q.position, dim));
    if (q.name.empty() || q.name.find_first_of(",\"\n\r") != std::string::npos)
      p.add(qp + "/name", "must be non-empty, without commas or quotes (a CSV column), got \"" + q.name + "\"");
    for (std::size_t j = 0; j < i; ++j)
      if (s.probes[j].name == q.name) p.add(qp + "/name", "must be unique, \"" + q.name + "\" is /probes/points/" + std::to_string(j));
  }
  if (p.list.empty()) {
    // Empty blocks: a block smaller than its spacing holds no particle.
    const auto counts = countBlockParticles(s);
    for (std::size_t i = 0; i < counts.size(); ++i)
      if (counts[i] == 0)
        p.add("/fluids/" + std::to_string(i), "empty fluid: the block holds no particle at spacing " + fmt(s.fluids[i].spacing));
    for (std::size_t i = 0; i < s.emitters.size(); ++i)
      if (emitterLayerSize(s, s.emitters[i]) == 0)
        p.add("/emitters/" + std::to_string(i) + "/radius", "too small: the nozzle holds no particle at spacing " + fmt(dx));
    // A periodic axis must hold two kernel supports (each particle sees one image across it).
    for (int k = 0; k < dim; ++k) {
      const auto u = static_cast<std::size_t>(k);
      if (s.periodic[u] && domainOk && s.domainMax[u] - s.domainMin[u] < 2 * s.supportRadius)
        p.add("/boundary/periodic/" + std::to_string(k), "the domain must be at least 2 x /kernel/support_radius (" +
                                                             fmt(2 * s.supportRadius) + ") long on a periodic axis, got " +
                                                             fmt(s.domainMax[u] - s.domainMin[u]));
    }
    // The solver's own checks (a safety net: the ranges above should already cover them).
    for (const auto& m : dim == 2 ? solverParamProblems<2>(s) : solverParamProblems<3>(s)) p.add("/wcsph", m);
  }
  if (!p.list.empty()) throw SceneError(source + ": invalid scene (" + std::to_string(p.list.size()) + " problem" +
                                            (p.list.size() == 1 ? "" : "s") + "):",
                                        p.list);

  // The resolved scene, every key explicit.
  json r;
  r["name"] = s.name;
  r["description"] = s.description;
  r["dimension"] = dim;
  r["domain"] = {{"min", vecJson(s.domainMin, dim)}, {"max", vecJson(s.domainMax, dim)}};
  r["particle_spacing"] = s.particleSpacing;
  r["gravity"] = vecJson(s.gravity, dim);
  r["fluids"] = json::array();
  for (const auto& b : s.fluids) {
    json f;
    if (b.shape == FluidBlockDesc::Shape::Box) {
      f["shape"] = "box";
      f["min"] = vecJson(b.min, dim);
      f["max"] = vecJson(b.max, dim);
    } else {
      f["shape"] = dim == 2 ? "disc" : "sphere";
      f["center"] = vecJson(b.center, dim);
      f["radius"] = b.radius;
    }
    f["spacing"] = b.spacing;
    f["rest_density"] = b.restDensity;
    f["velocity"] = vecJson(b.velocity, dim);
    r["fluids"].push_back(f);
  }
  r["emitters"] = json::array();
  for (const auto& e : s.emitters) {
    json f = {{"position", vecJson(e.position, dim)}, {"direction", vecJson(e.direction, dim)}, {"speed", e.speed},
              {"radius", e.radius}, {"rate", e.rate}, {"start", e.start}};
    if (std::isfinite(e.stop)) f["stop"] = e.stop;
    r["emitters"].push_back(f);
  }
  r["sinks"] = json::array();
  for (const auto& k : s.sinks) r["sinks"].push_back({{"min", vecJson(k.min, dim)}, {"max", vecJson(k.max, dim)}});
  r["initial_pressure"] = s.hydrostaticStart ? "hydrostatic" : "none";
  r["solver"] = s.solver;
  r["wcsph"] = {{"equation_of_state", s.taitEquation ? "tait" : "linear"},
                {"stiffness", s.stiffness},
                {"tait_exponent", s.taitExponent},
                {"viscosity", s.viscosity},
                {"alpha", s.alpha},
                {"beta", s.beta},
                {"epsilon", s.epsilon},
                {"clamp_negative_pressure", s.clampNegativePressure},
                {"reorder_interval", s.reorderInterval},
                {"check_finite", s.checkFinite}};
  r["wcsph"]["density"] = s.continuityDensity ? "continuity" : "summation";
  r["wcsph"]["density_diffusion"] = s.densityDiffusion;
  r["wcsph"]["background_pressure"] = s.backgroundPressure;
  r["kernel"] = {{"type", s.kernel}, {"support_radius", s.supportRadius}};
  json periodic = json::array();
  for (int k = 0; k < dim; ++k) periodic.push_back(s.periodic[static_cast<std::size_t>(k)]);
  r["boundary"] = {{"type", "box"},       {"restitution", s.restitution},
                   {"ghost_walls", s.ghostWalls}, {"wall", s.noSlip ? "no_slip" : "free_slip"},
                   {"periodic", periodic}};
  r["time"] = {{"end", s.endTime}, {"fixed_dt", s.fixedTimeStep}, {"cfl_factor", s.cflFactor}, {"max_dt", s.maxTimeStep}};
  r["probes"] = {{"interval", s.probeInterval}, {"points", json::array()}};
  for (const auto& q : s.probes)
    r["probes"]["points"].push_back({{"name", q.name},
                                     {"type", q.kind == ProbeDesc::Kind::Pressure ? "pressure" : "water_height"},
                                     {"position", vecJson(q.position, dim)}});
  r["output"] = {{"fps", s.fps}, {"formats", s.formats}, {"folder", s.outputFolder}};
  s.resolvedJson = r.dump(2);
  return s;
}

SceneDesc loadSceneFile(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(st)) throw SceneError(file.string() + ": no such scene file");
  if (std::filesystem::is_directory(st)) throw SceneError(file.string() + ": is a folder, not a scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot open the scene file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SceneError(file.string() + ": cannot read the scene file");
  return parseScene(ss.str(), file.string(), overrides, file.stem().string());
}

namespace {

template <int D>
std::vector<std::string> solverParamProblems(const SceneDesc& s) {
  WcsphParams<D> p;
  p.supportRadius = static_cast<Real>(s.supportRadius);
  p.stiffness = static_cast<Real>(s.stiffness);
  p.taitExponent = static_cast<Real>(s.taitExponent);
  p.viscosity = static_cast<Real>(s.viscosity);
  p.alpha = static_cast<Real>(s.alpha);
  p.beta = static_cast<Real>(s.beta);
  p.epsilon = static_cast<Real>(s.epsilon);
  p.cflFactor = static_cast<Real>(s.cflFactor);
  p.fixedTimeStep = static_cast<Real>(s.fixedTimeStep);
  p.maxTimeStep = static_cast<Real>(s.maxTimeStep);
  return p.validate();
}

template <int D>
std::size_t countSphere(const FluidBlockDesc& b) {
  std::size_t n = 0;
  forEachSpherePoint<D>(Vec<D>(0), static_cast<Real>(b.radius), static_cast<Real>(b.spacing), [&](const Vec<D>&) { ++n; });
  return n;
}

}  // namespace

KernelType kernelTypeOf(const SceneDesc& s) {
  return s.kernel == "wendland_c2" ? KernelType::WendlandC2 : KernelType::CubicSpline;
}

std::vector<std::size_t> countBlockParticles(const SceneDesc& s) {
  std::vector<std::size_t> out;
  for (const auto& b : s.fluids) {
    double estimate = 1;
    if (b.shape == FluidBlockDesc::Shape::Box) {
      for (int k = 0; k < s.dimension; ++k) {
        const auto u = static_cast<std::size_t>(k);
        // the same float arithmetic as addFluidBox
        const Real lo = static_cast<Real>(b.min[u]), hi = static_cast<Real>(b.max[u]), dx = static_cast<Real>(b.spacing);
        const double c = std::floor((hi - lo) / dx + Real(1e-4));
        estimate *= std::max(0.0, c);
      }
      out.push_back(estimate > 1e18 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(estimate));
    } else {
      const double r = b.radius / b.spacing;
      estimate = s.dimension == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r;
      if (estimate > 2e8) out.push_back(static_cast<std::size_t>(std::min(estimate, 1e18)));
      else out.push_back(s.dimension == 2 ? countSphere<2>(b) : countSphere<3>(b));
    }
  }
  return out;
}

std::size_t emitterLayerSize(const SceneDesc& s, const EmitterDesc& e) {
  const double r = e.radius / s.particleSpacing;
  if (r > 1e6) return static_cast<std::size_t>(-1);
  return s.dimension == 2 ? nozzleLattice<2>(Vec<2>(0, 1), static_cast<Real>(e.radius), static_cast<Real>(s.particleSpacing)).size()
                          : nozzleLattice<3>(Vec<3>(0, 0, 1), static_cast<Real>(e.radius), static_cast<Real>(s.particleSpacing)).size();
}

std::size_t emitterTotalParticles(const SceneDesc& s, const EmitterDesc& e) {
  const double layer = static_cast<double>(emitterLayerSize(s, e));
  const double rate = e.rate > 0 ? e.rate : layer * e.speed / s.particleSpacing;
  const double duration = std::min(e.stop, s.endTime) - e.start;
  if (duration <= 0) return 0;
  const double layers = std::floor(duration * rate / layer) + 1;
  const double n = layers * layer;
  return n > 1e18 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(n);
}

double estimateMemoryBytes(int dimension, double particles) {
  // Per particle: the ParticleSet arrays (3 vectors, 3 scalars, a 64-bit id), the solver's
  // P/rho^2, the grid's keys and sorted indices, a reorder buffer for the largest field, and
  // vector growth headroom (x1.5); plus the largest output buffer (about 64 bytes a particle).
  const double fields = 3.0 * dimension * sizeof(Real) + 3.0 * sizeof(Real) + 8;
  const double perParticle = 1.5 * (fields + sizeof(Real) + 16 + dimension * sizeof(Real)) + 64;
  return particles * perParticle + 64.0 * 1024 * 1024;
}

double availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 8e9;
}

void checkMemory(const SceneDesc& s, double available) {
  if (available <= 0) available = availableMemoryBytes();
  double n = 0;
  for (auto c : countBlockParticles(s)) n += static_cast<double>(c);
  for (const auto& e : s.emitters) n += static_cast<double>(emitterTotalParticles(s, e));
  const double need = estimateMemoryBytes(s.dimension, n);
  if (need > available) {
    std::ostringstream m;
    m.precision(3);
    m << "/fluids: too many particles: " << n << " particles need about " << need / 1e9 << " GB, but only "
      << available / 1e9 << " GB of memory are available (use a larger spacing)";
    throw SceneError(s.name + ": refused before building:", {m.str()});
  }
}

}  // namespace sph
