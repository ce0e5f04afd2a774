#include "sph/scene/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "json_reader.hpp"
#include "sph/geometry/mesh_solid.hpp"
#include "sph/geometry/shapes.hpp"
#include "sph/scene/fluid_block.hpp"

namespace sph {

using namespace scene_json;

namespace {

#include "default_scene.inc"  // kDefaultSceneJson: scenes/dam_break_2d.json, embedded by CMake

json vecJson(const Vec3d& v, int dim) {
  json a = json::array();
  for (int k = 0; k < dim; ++k) a.push_back(v[static_cast<std::size_t>(k)]);
  return a;
}

std::string vecText(const Vec3d& v, int dim) {
  return vecJson(v, dim).dump();
}

bool inside(const Vec3d& x, const SceneDesc& s, double tol) {
  for (int k = 0; k < s.dimension; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (x[u] < s.domainMin[u] - tol || x[u] > s.domainMax[u] + tol) return false;
  }
  return true;
}

/// "line L, column C" of the 0-based offset `at` in `text` (offsets past the end: its end).
std::string lineColumn(std::string_view text, std::size_t at) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) text[i] == '\n' ? (++line, col = 1) : ++col;
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// Parses a scene's text. A key given twice in one object is a problem at its JSON path (the
/// parser keeps the last silently, so the first would be ignored without a word).
json parseJson(std::string_view text, const std::string& source, Problems& p) {
  // where the parser is: per open object its keys and the current one, per array the index
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Level> levels;
  auto here = [&] {
    std::string path;
    for (const Level& l : levels) path += "/" + (l.object ? l.key : std::to_string(l.index));
    return path;
  };
  auto elementDone = [&] {
    if (!levels.empty() && !levels.back().object) ++levels.back().index;
  };
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        levels.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key:
        levels.back().key = parsed.get<std::string>();
        if (!levels.back().keys.insert(levels.back().key).second)
          p.add(here(), "is given twice in its object (a JSON reader keeps only the last: remove one)");
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        levels.pop_back();
        elementDone();
        break;
      case json::parse_event_t::value:
        elementDone();
        break;
    }
    return true;
  };
  // the parser takes a NUL for the end of the text, and would accept whatever follows it unread
  if (const std::size_t z = text.find('\0'); z != std::string_view::npos)
    throw SceneError(source + ": not valid JSON: " + lineColumn(text, z) + ": a NUL byte (a binary file?)");
  try {
    return json::parse(text.begin(), text.end(), track, true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the error
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw SceneError(source + ": not valid JSON: " + lineColumn(text, e.byte > 0 ? e.byte - 1 : 0) + ": " +
                     (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number too large for a double
    std::string what = e.what();
    const auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    // "number overflow parsing '1e999'" has no offset: the token's first place in the text gives it
    std::string where;
    if (const auto q = what.find("parsing '"); q != std::string::npos) {
      const std::string token = what.substr(q + 9, what.find('\'', q + 9) - (q + 9));
      if (const std::size_t at = token.empty() ? std::string_view::npos : text.find(token);
          at != std::string_view::npos)
        where = lineColumn(text, at) + ": ";
    }
    throw SceneError(source + ": not valid JSON: " + where + what);
  }
}

/// Applies one `a.b.0.c=value` override to the document.
void applyOverride(json& doc, const std::string& ov, Problems& p) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) {
    p.add("--set " + ov, "must be key.path=value");
    return;
  }
  const std::string key = ov.substr(0, eq), text = ov.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::out_of_range&) {  // 1e400: a number, but none a double holds
    p.add("--set " + key, "not valid JSON: number overflow, got " + text);
    return;
  } catch (const json::exception&) {
    value = text;  // not JSON: a plain string
  }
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
    } else if (cur->is_null() && std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      // an index into what the scene does not have: it would become an object with a key "0"
      p.add("--set " + key, path.substr(0, path.rfind('/')) + " is not in the scene: an index needs an array to index");
      return;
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

// --- the readers, one per part of the scene ------------------------------------------------

/// What one entry of `solids` (or a polygon- or mesh-shaped fluid block) says, dimension-free (vectors as three
/// numbers).
struct SolidInput {
  std::string shape;
  Interior interior = Interior::Solid;
  Vec3d min{}, max{}, center{}, point{}, normal{}, axis{0, 0, 1};
  double radius = 0, height = 0, voxelSize = 0;
  std::vector<Vec3d> points;
  Vec3d translation{};
  double angle = 0, scale = 1;
  Vec3d rotationAxis{0, 0, 1};
  std::filesystem::path file;
};

/// What the geometry checks need to know about the parts read before them.
struct ReadState {
  bool domainOk = true;
  std::vector<bool> fluidOk;            ///< the block's own keys were fine: check its geometry
  std::vector<SolidInput> fluidShapes;  ///< per block: a polygon's or mesh's keys, built after readCommon
};

/// The keys a solid and a shaped fluid block share: the placement (translation, rotation, scale)
/// and a polygon's points or a mesh's file (relative to `baseDir`) and voxel size. Returns the
/// mesh file as written ("" for the other shapes).
std::string readShapeKeys(Obj& o, const std::string& fp, int dim, const std::filesystem::path& baseDir, SolidInput& in,
                          Problems& p) {
  in.translation = o.vec("translation", dim, {}, Range::any());
  {
    Obj rot(p, o.get("rotation"), fp + "/rotation");
    in.angle = rot.number("angle", 0, Range::any());
    if (dim == 3) in.rotationAxis = rot.vec("axis", 3, {0, 0, 1}, Range::any());
  }
  in.scale = o.number("scale", 1, Range::any());
  std::string file;
  if (in.shape == "polygon") {
    if (!o.has("points")) p.add(fp + "/points", "is required (an array of [x, y] corners)");
    o.array("points", [&](const json& q, const std::string& qp) {
      if (!q.is_array() || q.size() != 2) {
        p.add(qp, "must be an array of 2 numbers (a corner), got " +
                      (q.is_array() ? std::to_string(q.size()) + " elements" : describe(q)));
        return;
      }
      Vec3d c{};
      for (std::size_t k = 0; k < 2; ++k) c[k] = o.numberValue(q[k], qp + "/" + std::to_string(k), 0, Range::any());
      in.points.push_back(c);
    });
  } else if (in.shape == "mesh") {
    file = o.string("file", "");
    if (!o.has("file")) p.add(fp + "/file", "is required (a mesh file: OBJ, STL, PLY; relative to the scene file)");
    in.file = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : baseDir / file;
    in.voxelSize = o.number("voxel_size", 0, Range::atLeast(0), false, "(0: the particle spacing)");
  }
  return file;
}

void readHeader(Obj& root, SceneDesc& s, Problems& p, const std::string& defaultName) {
  s.name = root.string("name", defaultName);
  const bool control = std::any_of(s.name.begin(), s.name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;  // NUL, newline, ...: no file name
  });
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos || s.name == "." || s.name == ".." || control)
    p.add("/name", "must be a non-empty name without '/' or control characters, got " + json(s.name).dump());
  s.description = root.string("description", "");
  const json* dj = root.get("dimension");
  if (!dj)
    p.add("/dimension", "is required (2 or 3)");
  else if (!dj->is_number_integer() || (dj->get<long long>() != 2 && dj->get<long long>() != 3))
    p.add("/dimension", "must be 2 or 3, got " + describe(*dj));
  else
    s.dimension = dj->get<int>();
}

void readDomain(Obj& root, SceneDesc& s, Problems& p, ReadState& st) {
  const int dim = s.dimension;
  const json* dom = root.get("domain");
  if (!dom) p.add("/domain", "is required (an object with min and max)");
  const std::size_t before = p.size();
  Obj o(p, dom, "/domain");
  s.domainMin = o.vec("min", dim, {}, Range::any(), dom != nullptr);
  s.domainMax = o.vec("max", dim, {}, Range::any(), dom != nullptr);
  for (int k = 0; k < dim; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (o.has("min") && o.has("max") && !(s.domainMax[u] > s.domainMin[u]))
      p.add("/domain/max/" + std::to_string(k), "must be > /domain/min/" + std::to_string(k) + " (" +
                                                    fmt(s.domainMin[u]) + "), got " + fmt(s.domainMax[u]));
  }
  st.domainOk = p.size() == before;
}

void readFluids(Obj& root, SceneDesc& s, Problems& p, ReadState& st, const std::filesystem::path& baseDir) {
  const int dim = s.dimension;
  const double dx = s.particleSpacing > 0 && std::isfinite(s.particleSpacing) ? s.particleSpacing : 0;
  root.array("fluids", [&](const json& f, const std::string& fp) {
    const std::size_t before = p.size();
    Obj o(p, &f, fp);
    FluidBlockDesc b;
    SolidInput in;
    const std::string shape =
        o.string("shape", "box", {"box", dim == 2 ? "disc" : "sphere", dim == 2 ? "polygon" : "mesh"});
    b.shapeName = shape;
    b.shape = shape == "box"                         ? FluidBlockDesc::Shape::Box
              : shape == "disc" || shape == "sphere" ? FluidBlockDesc::Shape::Sphere
                                                     : FluidBlockDesc::Shape::Solid;
    if (b.shape == FluidBlockDesc::Shape::Box) {
      b.min = o.vec("min", dim, {}, Range::any(), true);
      b.max = o.vec("max", dim, {}, Range::any(), true);
    } else if (b.shape == FluidBlockDesc::Shape::Sphere) {
      b.center = o.vec("center", dim, {}, Range::any(), true);
      b.radius = o.number("radius", 0, Range::positive(), true);
    } else {
      // the inside of a polygon or a closed mesh, placed as a solid is (built after readCommon)
      in.shape = shape;
      readShapeKeys(o, fp, dim, baseDir, in, p);
    }
    st.fluidShapes.push_back(in);
    b.spacing = o.number("spacing", dx, Range::positive());
    b.restDensity = o.number("rest_density", 1000, Range::positive());
    b.velocity = o.vec("velocity", dim, {}, Range::any());
    s.fluids.push_back(b);
    st.fluidOk.push_back(p.size() == before);
  });
}

template <int D>
Vec<D> vecOf(const Vec3d& v) {
  Vec<D> out;
  for (int k = 0; k < D; ++k) out[k] = static_cast<Real>(v[static_cast<std::size_t>(k)]);
  return out;
}

/// The Solid<D> of an entry; throws GeometryError (key relative to the entry).
template <int D>
std::shared_ptr<const Solid<D>> buildSolid(const SolidInput& in, double dx, double h) {
  Placement<D> pl;
  pl.translation = vecOf<D>(in.translation);
  pl.angle = static_cast<Real>(in.angle);
  pl.axis = glm::vec<3, Real>(vecOf<3>(in.rotationAxis));
  pl.scale = static_cast<Real>(in.scale);
  std::shared_ptr<const Shape<D>> shape;
  if (in.shape == "box") {
    shape = std::make_shared<Box<D>>(vecOf<D>(in.min), vecOf<D>(in.max));
  } else if (in.shape == "sphere") {
    shape = std::make_shared<Sphere<D>>(vecOf<D>(in.center), static_cast<Real>(in.radius));
  } else if (in.shape == "plane") {
    shape = std::make_shared<HalfSpace<D>>(vecOf<D>(in.point), vecOf<D>(in.normal));
  } else if constexpr (D == 2) {
    std::vector<Vec<2>> pts;
    for (const auto& q : in.points) pts.push_back(vecOf<2>(q));
    shape = std::make_shared<Polygon>(std::move(pts));
  } else {
    if (in.shape == "cylinder") {
      shape = std::make_shared<Cylinder>(vecOf<3>(in.center), static_cast<Real>(in.radius),
                                         static_cast<Real>(in.height), vecOf<3>(in.axis));
    } else {
      // the band: the shell (h) and one spacing beyond it (docs/geometry.md, Band and voxel)
      const MeshSdfOptions opt{static_cast<Real>(in.voxelSize > 0 ? in.voxelSize : dx), static_cast<Real>(h + dx)};
      return std::make_shared<const Solid<3>>(loadMeshSolid(in.file.string(), opt, pl, in.interior));
    }
  }
  return std::make_shared<const Solid<D>>(shape, pl, in.interior);
}

/// One signal of `motion` (geometry/motion.hpp) at `sp`: `n` components (the translation's D, or
/// the rotation's angle, given in degrees and stored in radians: `toRad`).
Signal readSignal(Obj& parent, const std::string& key, int n, bool angle, Problems& p) {
  Signal sig;
  const json* v = parent.get(key);
  if (!v) return sig;
  const std::string sp = parent.path(key);
  Obj o(p, v, sp);
  const std::size_t before = p.size();
  const double unit = angle ? M_PI / 180 : 1;
  sig.components = n;
  const std::string type = o.string("type", "", {"constant", "sinusoid", "keyframes"});
  if (!o.has("type")) p.add(sp + "/type", "is required (\"constant\", \"sinusoid\" or \"keyframes\")");
  auto values = [&](const std::string& k, bool required) {
    std::vector<double> out(static_cast<std::size_t>(n), 0);
    if (angle) {
      out[0] = o.number(k, 0, Range::any(), required) * unit;
    } else {
      const Vec3d w = o.vec(k, n, {}, Range::any(), required);
      for (int c = 0; c < n; ++c) out[static_cast<std::size_t>(c)] = w[static_cast<std::size_t>(c)];
    }
    return out;
  };
  if (type == "constant") {
    sig.kind = Signal::Kind::Constant;
    sig.rate = values(angle ? "angular_velocity" : "velocity", true);
  } else if (type == "sinusoid") {
    sig.kind = Signal::Kind::Sinusoid;
    sig.amplitude = values("amplitude", true);
    sig.period = o.number("period", 1, Range::positive(), true);
    sig.phase = o.number("phase", 0, Range::any(), false, "(degrees)") * M_PI / 180;
  } else if (type == "keyframes") {
    sig.kind = Signal::Kind::Keyframes;
    const std::string vk = angle ? "angles" : "positions";
    o.array("times", [&](const json& q, const std::string& qp) {
      const std::size_t known = p.size();
      const double t = o.numberValue(q, qp, 0, Range::atLeast(0));
      if (p.size() == known && !sig.times.empty() && !(t > sig.times.back()))
        p.add(qp, "must be > the time before it (" + fmt(sig.times.back()) + "), got " + fmt(t));
      sig.times.push_back(t);
    });
    o.array(vk, [&](const json& q, const std::string& qp) {
      if (angle) {
        sig.values.push_back(o.numberValue(q, qp, 0, Range::any()) * unit);
        return;
      }
      if (!q.is_array() || q.size() != static_cast<std::size_t>(n)) {
        p.add(qp, "must be an array of " + std::to_string(n) + " numbers, got " +
                      (q.is_array() ? std::to_string(q.size()) + " elements" : describe(q)));
        for (int c = 0; c < n; ++c) sig.values.push_back(0);
        return;
      }
      for (int c = 0; c < n; ++c)
        sig.values.push_back(
            o.numberValue(q[static_cast<std::size_t>(c)], qp + "/" + std::to_string(c), 0, Range::any()));
    });
    if (sig.times.size() < 2) p.add(sp + "/times", "needs at least 2 keyframe times (s, increasing)");
    if (sig.values.size() != sig.times.size() * static_cast<std::size_t>(n))
      p.add(sp + "/" + vk, "needs one entry per time (" + std::to_string(sig.times.size()) + "), got " +
                               std::to_string(sig.values.size() / static_cast<std::size_t>(n)));
  }
  // a rate no double holds (keyframes 1e-300 s apart, a period of 1e-30 s): the walls' speed
  // enters every solver's step, and WCSPH's sound speed
  if (p.size() == before && sig.kind != Signal::Kind::None)
    for (int c = 0; c < n; ++c)
      if (!std::isfinite(sig.maxRate(c))) {
        p.add(sp, std::string("gives an infinite ") + (angle ? "angular velocity" : "speed") +
                      " (its times or period too short for its values)");
        break;
      }
  o.finish();
  return sig;
}

/// `solids`: each entry read, then built into its Solid (the geometry's errors at the entry's
/// path). Needs the spacing and the support radius (mesh bands), so it runs after readCommon.
void readSolids(Obj& root, SceneDesc& s, Problems& p, const std::filesystem::path& baseDir) {
  const int dim = s.dimension;
  const double dx = s.particleSpacing, h = s.common.supportRadius;
  const std::vector<std::string> shapes = dim == 2
                                              ? std::vector<std::string>{"box", "sphere", "plane", "polygon"}
                                              : std::vector<std::string>{"box", "sphere", "cylinder", "plane", "mesh"};
  root.array("solids", [&](const json& f, const std::string& fp) {
    const std::size_t before = p.size();
    Obj o(p, &f, fp);
    SolidInput in;
    SolidDesc d;
    if (o.present() && !o.has("shape")) {
      std::string list;
      for (const auto& a : shapes) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      p.add(fp + "/shape", "is required (one of " + list + ")");
    }
    in.shape = d.shape = o.string("shape", "", shapes);
    in.interior = o.string("inside", "solid", {"solid", "fluid"}) == "fluid" ? Interior::Fluid : Interior::Solid;
    d.file = readShapeKeys(o, fp, dim, baseDir, in, p);
    if (in.shape == "mesh") d.resolvedFile = in.file.string();
    if (in.shape == "box") {
      in.min = o.vec("min", dim, {}, Range::any(), true);
      in.max = o.vec("max", dim, {}, Range::any(), true);
    } else if (in.shape == "sphere" || in.shape == "cylinder") {
      in.center = o.vec("center", dim, {}, Range::any(), true);
      in.radius = o.number("radius", 0, Range::any(), true);
      if (in.shape == "cylinder") {
        in.height = o.number("height", 0, Range::any(), true);
        in.axis = o.vec("axis", 3, {0, 0, 1}, Range::any());
      }
    } else if (in.shape == "plane") {
      in.point = o.vec("point", dim, {}, Range::any(), true);
      in.normal = o.vec("normal", dim, {}, Range::any(), true);
    }
    if (const json* mv = o.get("motion")) {
      Obj m(p, mv, fp + "/motion");
      d.translation = readSignal(m, "translation", dim, false, p);
      d.rotation = readSignal(m, "rotation", 1, true, p);
      d.centerGiven = m.has("center");
      d.center = m.vec("center", dim, {}, Range::any());
      if (dim == 3) {
        d.axis = m.vec("axis", 3, {0, 0, 1}, Range::any());
        const double len = std::sqrt(d.axis[0] * d.axis[0] + d.axis[1] * d.axis[1] + d.axis[2] * d.axis[2]);
        if (!(len > 0))
          p.add(fp + "/motion/axis", "must be a non-zero vector, got " + vecText(d.axis, 3));
        else
          for (auto& c : d.axis) c /= len;
      }
      if (m.present() && !d.moves())
        p.add(fp + "/motion", "needs a \"translation\" or a \"rotation\" (each with its \"type\")");
      m.finish();
    }
    o.finish();
    if (p.size() == before && dx > 0 && h > 0 && std::isfinite(h)) {
      try {
        if (dim == 2)
          d.solid2 = buildSolid<2>(in, dx, h);
        else
          d.solid3 = buildSolid<3>(in, dx, h);
      } catch (const GeometryError& e) {
        p.add(fp + (e.key.empty() ? "" : "/" + e.key), e.message);
      }
    }
    s.solids.push_back(std::move(d));
  });
}

/// The polygons and meshes of shaped fluid blocks, as solids (distance < 0 inside), once the
/// spacing and the support radius are known; a geometry problem at the block's path.
void buildFluidShapes(SceneDesc& s, Problems& p, ReadState& st) {
  const double dx = s.particleSpacing, h = s.common.supportRadius;
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    FluidBlockDesc& b = s.fluids[i];
    if (b.shape != FluidBlockDesc::Shape::Solid || !st.fluidOk[i] || !(dx > 0 && h > 0 && std::isfinite(h))) continue;
    try {
      if (s.dimension == 2)
        b.solid2 = buildSolid<2>(st.fluidShapes[i], dx, h);
      else
        b.solid3 = buildSolid<3>(st.fluidShapes[i], dx, h);
    } catch (const GeometryError& e) {
      p.add("/fluids/" + std::to_string(i) + (e.key.empty() ? "" : "/" + e.key), e.message);
      st.fluidOk[i] = false;
    }
  }
}

void readEmitters(Obj& root, SceneDesc& s, Problems& p) {
  const int dim = s.dimension;
  root.array("emitters", [&](const json& f, const std::string& fp) {
    Obj o(p, &f, fp);
    EmitterDesc e;
    e.position = o.vec("position", dim, {}, Range::any(), true);
    Vec3d up{};
    up[static_cast<std::size_t>(dim - 1)] = 1;
    e.direction = o.vec("direction", dim, up, Range::any());
    e.speed = o.number("speed", 0, Range::positive(), true);
    e.radius = o.number("radius", 0, Range::positive(), true);
    e.rate = o.number("rate", 0, Range::atLeast(0));
    e.start = o.number("start", 0, Range::atLeast(0));
    e.stop = o.number("stop", INFINITY, Range::positive());
    if (!o.has("stop")) e.stop = INFINITY;
    s.emitters.push_back(e);
  });
}

void readSinks(Obj& root, SceneDesc& s, Problems& p) {
  root.array("sinks", [&](const json& f, const std::string& fp) {
    Obj o(p, &f, fp);
    SinkDesc k;
    k.min = o.vec("min", s.dimension, {}, Range::any(), true);
    k.max = o.vec("max", s.dimension, {}, Range::any(), true);
    s.sinks.push_back(k);
  });
}

/// A probe's "type" and the kind it names.
constexpr Choice kProbeKinds[] = {{"pressure", static_cast<int>(ProbeDesc::Kind::Pressure)},
                                  {"water_height", static_cast<int>(ProbeDesc::Kind::WaterHeight)},
                                  {"wetted_height", static_cast<int>(ProbeDesc::Kind::WettedHeight)}};

void readProbes(Obj& root, SceneDesc& s, Problems& p) {
  Obj o(p, root.get("probes"), "/probes");
  s.probeInterval = o.number("interval", 0, Range::atLeast(0));
  o.array("points", [&](const json& f, const std::string& fp) {
    Obj q(p, &f, fp);
    ProbeDesc d;
    d.name = q.string("name", "probe" + std::to_string(s.probes.size()));
    d.kind = static_cast<ProbeDesc::Kind>(q.choice("type", static_cast<int>(ProbeDesc::Kind::Pressure), kProbeKinds));
    d.position = q.vec("position", s.dimension, {}, Range::any(), true);
    s.probes.push_back(d);
  });
}

/// The widest kernel support a scene may ask for, in particle spacings.
constexpr double kMaxSupportSpacings = 50;

/// The parameters every solver shares (kernel, gravity, time step limits, numerics).
void readCommon(Sections& sec, SceneDesc& s, Problems& p) {
  const double dx = s.particleSpacing > 0 && std::isfinite(s.particleSpacing) ? s.particleSpacing : 0;
  s.common = CommonParams::defaults(s.dimension);
  s.common.supportRadius = static_cast<Real>(2 * dx);
  if (!s.fluids.empty()) s.common.restDensity = static_cast<Real>(s.fluids.front().restDensity);
  JsonParamReader r(sec, nullptr, s.dimension);
  s.common.describe(r);
  const double h = s.common.supportRadius;
  if (dx > 0 && std::isfinite(h) && h > 0 && !(h > static_cast<double>(static_cast<Real>(dx))))
    p.add("/kernel/support_radius",
          "must be > /particle_spacing (" + fmt(dx) + "; 2 x spacing is usual), got " + fmt(h));
  // (a support of 1e38 m left the kernel's normalisation at 0 in float: every mass infinite)
  if (dx > 0 && std::isfinite(h) && h > kMaxSupportSpacings * dx)
    p.add("/kernel/support_radius",
          "must be at most " + fmt(kMaxSupportSpacings) + " x /particle_spacing (" + fmt(kMaxSupportSpacings * dx) +
              " m; there a particle has about 7,900 neighbours in 2D, 520,000 in 3D), got " + fmt(h));
}

/// `solver` and the solver's own section; the sections of the other registered solvers are
/// refused (their keys would be silently ignored).
void readSolver(Obj& root, Sections& sec, SceneDesc& s, Problems& p) {
  std::vector<std::string> names;
  for (const auto& e : solverRegistry()) names.push_back(e.name);
  s.solver = root.string("solver", "wcsph", names);
  const SolverEntry* entry = findSolver(s.solver);
  for (const auto& e : solverRegistry())
    if (e.name != s.solver && root.has(e.name)) {
      // null (`--set wcsph=null` when switching a scene to another solver) counts as absent
      if (!root.get(e.name)->is_null())
        p.add("/" + e.name, "parameters of solver \"" + e.name + "\", but /solver is \"" + s.solver +
                                "\" (remove the section, or --set " + e.name + "=null)");
    }
  if (!entry) return;
  auto params = entry->defaults();
  Obj own(p, root.get(entry->name), "/" + entry->name);
  JsonParamReader r(sec, &own, s.dimension);
  params->describe(r);
  params->completeDefaults([&](std::string_view key) { return own.has(std::string(key)); });
  for (const auto& m : params->crossProblems(s.common)) {
    const auto colon = m.find(": ");
    p.add("/" + entry->name + "/" + m.substr(0, colon), colon == std::string::npos ? m : m.substr(colon + 2));
  }
  s.solverParams = std::move(params);
}

void readBoundary(Obj& root, SceneDesc& s, Problems& p) {
  Obj o(p, root.get("boundary"), "/boundary");
  o.string("type", "box", {"box"});
  Sections none(p, o);  // the walls' keys are all in /boundary
  JsonParamReader r(none, &o, s.dimension);
  s.walls.describe(r);
  s.periodic = o.flags("periodic", s.dimension, {});
}

void readTime(Sections& sec, SceneDesc& s, Problems&) {
  s.endTime = sec.at("time", nullptr).number("end", 1, Range::positive());
}

void readOutput(Obj& root, SceneDesc& s, Problems& p) {
  Obj o(p, root.get("output"), "/output");
  s.fps = o.number("fps", 30, Range::atLeast(0));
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
  o.array("fields", [&](const json& f, const std::string& fp) {
    if (!f.is_string() || f.get<std::string>().empty())
      p.add(fp, "must be the name of a particle array, got " + describe(f));
    else if (std::find(s.outputFields.begin(), s.outputFields.end(), f.get<std::string>()) == s.outputFields.end())
      s.outputFields.push_back(f.get<std::string>());
  });
  s.outputFolder = o.string("folder", "");
}

// --- checks across parts, once the values themselves are known to be sane ---------------------

/// Whether a polygon- or mesh-shaped block `a` or `b` (at least one) puts a lattice point where
/// the other block puts one too: one of the shaped block's points inside the other block.
template <int D>
bool shapedBlocksOverlap(const FluidBlockDesc& a, const FluidBlockDesc& b, const SceneDesc& s, double tol) {
  using Shape = FluidBlockDesc::Shape;
  const FluidBlockDesc& shaped = a.shape == Shape::Solid ? a : b;
  const FluidBlockDesc& other = a.shape == Shape::Solid ? b : a;
  if (!shaped.solid<D>() || (other.shape == Shape::Solid && !other.solid<D>())) return false;
  const auto in = [&](const Vec<D>& x) {
    switch (other.shape) {
      case Shape::Box:
        for (int k = 0; k < D; ++k) {
          const auto u = static_cast<std::size_t>(k);
          if (!(x[k] > other.min[u] + tol && x[k] < other.max[u] - tol)) return false;
        }
        return true;
      case Shape::Sphere: {
        double d2 = 0;
        for (int k = 0; k < D; ++k) d2 += std::pow(x[k] - other.center[static_cast<std::size_t>(k)], 2);
        return std::sqrt(d2) < other.radius - tol;
      }
      case Shape::Solid:
        return other.solid<D>()->distance(x) < 0;
    }
    return false;
  };
  bool hit = false;
  forEachSolidPoint<D>(*shaped.solid<D>(), vecOf<D>(s.domainMin), static_cast<Real>(shaped.spacing),
                       [&](const Vec<D>& x) { hit = hit || in(x); });
  return hit;
}

void checkFluids(const SceneDesc& s, Problems& p, const ReadState& st, double tol) {
  const int dim = s.dimension;
  if (s.fluids.empty() && s.emitters.empty())
    p.add("/fluids", "no fluid: the scene has no fluid blocks and no emitters");
  double rho0 = 0;
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    const auto& b = s.fluids[i];
    const std::string fp = "/fluids/" + std::to_string(i);
    if (!st.fluidOk[i]) continue;
    if (i == 0)
      rho0 = b.restDensity;
    else if (b.restDensity != rho0)
      p.add(fp + "/rest_density", "must equal /fluids/0/rest_density (" + fmt(rho0) +
                                      "): the solver has one fluid, got " + fmt(b.restDensity));
    if (b.shape == FluidBlockDesc::Shape::Box) {
      bool ordered = true;
      for (int k = 0; k < dim; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (!(b.max[u] > b.min[u])) {
          ordered = false;
          p.add(fp + "/max/" + std::to_string(k),
                "must be > " + fp + "/min/" + std::to_string(k) + " (" + fmt(b.min[u]) + "), got " + fmt(b.max[u]));
        }
      }
      if (ordered && st.domainOk && (!inside(b.min, s, tol) || !inside(b.max, s, tol)))
        p.add(fp, "fluid outside the domain: box " + vecText(b.min, dim) + " .. " + vecText(b.max, dim) +
                      " is not inside the domain " + vecText(s.domainMin, dim) + " .. " + vecText(s.domainMax, dim));
    } else if (b.shape == FluidBlockDesc::Shape::Solid) {
      // the shape's bounds (its surface as placed) inside the domain
      Vec3d lo{}, hi{};
      if (dim == 2 && b.solid2) {
        const Aabb<2> a = b.solid2->surfaceBounds();
        for (int k = 0; k < 2; ++k)
          lo[static_cast<std::size_t>(k)] = a.min[k], hi[static_cast<std::size_t>(k)] = a.max[k];
      } else if (dim == 3 && b.solid3) {
        const Aabb<3> a = b.solid3->surfaceBounds();
        for (int k = 0; k < 3; ++k)
          lo[static_cast<std::size_t>(k)] = a.min[k], hi[static_cast<std::size_t>(k)] = a.max[k];
      } else {
        continue;
      }
      // the bounds are floats: written as such (0.1, not 0.10000000149)
      const auto text = [&](const Vec3d& v) {
        std::string t = "[";
        for (int k = 0; k < dim; ++k)
          t += (k ? "," : "") + formatNumber(static_cast<Real>(v[static_cast<std::size_t>(k)]));
        return t + "]";
      };
      if (st.domainOk && (!inside(lo, s, tol) || !inside(hi, s, tol)))
        p.add(fp, "fluid outside the domain: the " + b.shapeName + " spans " + text(lo) + " .. " + text(hi) +
                      ", not inside the domain " + vecText(s.domainMin, dim) + " .. " + vecText(s.domainMax, dim));
    } else {
      Vec3d lo = b.center, hi = b.center;
      for (int k = 0; k < dim; ++k)
        lo[static_cast<std::size_t>(k)] -= b.radius, hi[static_cast<std::size_t>(k)] += b.radius;
      if (b.radius > 0 && st.domainOk && (!inside(lo, s, tol) || !inside(hi, s, tol)))
        p.add(fp, "fluid outside the domain: " + std::string(dim == 2 ? "disc" : "sphere") + " at " +
                      vecText(b.center, dim) + " of radius " + fmt(b.radius) + " is not inside the domain " +
                      vecText(s.domainMin, dim) + " .. " + vecText(s.domainMax, dim));
    }
  }
  // Blocks that overlap fill the overlap twice: two particles at each of its lattice sites, twice
  // the mass there. (Blocks that meet along a face do not overlap.)
  const auto overlap = [&](const FluidBlockDesc& a, const FluidBlockDesc& b) {
    const auto boxSphere = [&](const FluidBlockDesc& box, const FluidBlockDesc& ball) {
      double d2 = 0;  // squared distance from the centre to the box
      for (int k = 0; k < dim; ++k) {
        const auto u = static_cast<std::size_t>(k);
        const double c = std::clamp(ball.center[u], box.min[u], box.max[u]) - ball.center[u];
        d2 += c * c;
      }
      return std::sqrt(d2) < ball.radius - tol;
    };
    using Shape = FluidBlockDesc::Shape;
    if (a.shape == Shape::Solid || b.shape == Shape::Solid)
      return dim == 2 ? shapedBlocksOverlap<2>(a, b, s, tol) : shapedBlocksOverlap<3>(a, b, s, tol);
    if (a.shape == Shape::Box && b.shape == Shape::Box) {
      for (int k = 0; k < dim; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (!(std::min(a.max[u], b.max[u]) - std::max(a.min[u], b.min[u]) > tol)) return false;
      }
      return true;
    }
    if (a.shape == Shape::Sphere && b.shape == Shape::Sphere) {
      double d2 = 0;
      for (int k = 0; k < dim; ++k) {
        const double c = a.center[static_cast<std::size_t>(k)] - b.center[static_cast<std::size_t>(k)];
        d2 += c * c;
      }
      return std::sqrt(d2) < a.radius + b.radius - tol;
    }
    return a.shape == Shape::Box ? boxSphere(a, b) : boxSphere(b, a);
  };
  for (std::size_t i = 1; i < s.fluids.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (st.fluidOk[i] && st.fluidOk[j] && overlap(s.fluids[i], s.fluids[j])) {
        p.add("/fluids/" + std::to_string(i), "overlaps /fluids/" + std::to_string(j) +
                                                  ": the overlap would hold two particles at each lattice site; let "
                                                  "the blocks meet without overlapping");
        break;
      }
}

void checkEmittersSinksProbes(SceneDesc& s, Problems& p, const ReadState& st, double tol) {
  const int dim = s.dimension;
  for (std::size_t i = 0; i < s.emitters.size(); ++i) {
    auto& e = s.emitters[i];
    const std::string ep = "/emitters/" + std::to_string(i);
    double len = 0;
    for (int k = 0; k < dim; ++k)
      len += e.direction[static_cast<std::size_t>(k)] * e.direction[static_cast<std::size_t>(k)];
    len = std::sqrt(len);
    if (!(len > 0) || !std::isfinite(len))
      p.add(ep + "/direction", "must be a non-zero vector, got " + vecText(e.direction, dim));
    else
      for (int k = 0; k < dim; ++k) e.direction[static_cast<std::size_t>(k)] /= len;
    if (st.domainOk && !inside(e.position, s, tol))
      p.add(ep + "/position", "must be inside the domain, got " + vecText(e.position, dim));
    if (std::isfinite(e.start) && !(e.stop > e.start))
      p.add(ep + "/stop", "must be > start (" + fmt(e.start) + "), got " + fmt(e.stop));
  }
  for (std::size_t i = 0; i < s.sinks.size(); ++i) {
    const auto& k = s.sinks[i];
    for (int a = 0; a < dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      if (!(k.max[u] > k.min[u]))
        p.add("/sinks/" + std::to_string(i) + "/max/" + std::to_string(a),
              "must be > /sinks/" + std::to_string(i) + "/min/" + std::to_string(a) + " (" + fmt(k.min[u]) + "), got " +
                  fmt(k.max[u]));
    }
  }
  for (std::size_t i = 0; i < s.sinks.size() && st.domainOk; ++i) {
    const auto& k = s.sinks[i];
    bool meets = true;  // the sink's box and the domain overlap
    for (int a = 0; a < dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      meets = meets && k.min[u] < s.domainMax[u] && k.max[u] > s.domainMin[u];
    }
    if (!meets)
      p.add("/sinks/" + std::to_string(i), "lies outside the domain (" + vecText(s.domainMin, dim) + " to " +
                                               vecText(s.domainMax, dim) + "): it would remove nothing");
  }
  if (const std::string why = tooManyFrames(s.fps, s.endTime); !why.empty())
    p.add("/output/fps", why + " (/time/end); lower it (the frame times also shorten the steps)");
  // a step so short that the run could not end: fixed, or the adaptive step's upper bound
  const bool fixed = s.common.fixedTimeStep > 0;
  const double dtBound = fixed ? s.common.fixedTimeStep : s.common.maxTimeStep;
  // (the step is a float: 1e-9 s is stored as 9.99999972e-10, and its 1e9 steps are allowed)
  if (const double steps = s.endTime / dtBound;
      std::isfinite(s.endTime) && dtBound > 0 && steps > kMaxSteps * 1.000001) {
    char count[32];
    std::snprintf(count, sizeof count, "%.3g", steps);
    p.add(fixed ? "/time/fixed_dt" : "/time/max_dt", "gives " + std::string(fixed ? "" : "at least ") + count +
                                                         " steps to /time/end (" + fmt(s.endTime) + " s), more than " +
                                                         fmt(kMaxSteps) + ", got " + fmt(dtBound));
  }
  for (std::size_t i = 0; i < s.probes.size(); ++i) {
    const auto& q = s.probes[i];
    const std::string qp = "/probes/points/" + std::to_string(i);
    if (st.domainOk && !inside(q.position, s, tol))
      p.add(qp + "/position", "outside the domain, got " + vecText(q.position, dim));
    const bool control = std::any_of(q.name.begin(), q.name.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;  // NUL, tab, line breaks, ...
    });
    if (q.name.empty() || q.name.find_first_of(",\"") != std::string::npos || control || q.name == "t")
      p.add(qp + "/name",
            "must be non-empty, without commas, quotes or control characters (line breaks, tabs, NUL), and not \"t\" "
            "(a column of probes.csv beside its time column t), got " +
                json(q.name).dump());
    for (std::size_t j = 0; j < i; ++j)
      if (s.probes[j].name == q.name)
        p.add(qp + "/name", "must be unique, \"" + q.name + "\" is /probes/points/" + std::to_string(j));
  }
}

/// Solids against the domain, and the fluid they leave: a solid whose surface reaches beyond the
/// domain by more than one support radius (or a plane that does not cut it) is refused, as is a
/// fluid block all of whose particles start inside solids.
template <int D>
void checkSolidsIn(SceneDesc& s, Problems& p) {
  const Vec<D> lo = vecOf<D>(s.domainMin), hi = vecOf<D>(s.domainMax);
  const double h = s.common.supportRadius;
  std::vector<Solid<D>> solids;
  for (std::size_t i = 0; i < s.solids.size(); ++i) {
    const Solid<D>& solid = s.solids[i].template solid<D>();
    solids.push_back(solid);
    const std::string fp = "/solids/" + std::to_string(i);
    const Aabb<D> b = solid.surfaceBounds();
    if (b.bounded()) {
      bool within = true;
      for (int k = 0; k < D; ++k) within = within && b.min[k] >= lo[k] - h && b.max[k] <= hi[k] + h;
      if (!within) {
        auto text = [](const Vec<D>& v) {
          std::string t = "[";
          for (int k = 0; k < D; ++k) t += (k ? ", " : "") + formatNumber(v[k]);
          return t + "]";
        };
        p.add(fp, "solid outside the domain: its surface spans " + text(b.min) + " .. " + text(b.max) +
                      ", beyond the domain " + vecText(s.domainMin, D) + " .. " + vecText(s.domainMax, D) +
                      " by more than the support radius " + fmt(h));
      }
    } else {
      // a plane: its material must meet the domain (a corner inside it) and leave room for fluid
      int behind = 0;
      for (int c = 0; c < (1 << D); ++c) {
        Vec<D> x;
        for (int k = 0; k < D; ++k) x[k] = (c >> k) & 1 ? hi[k] : lo[k];
        if (solid.distance(x) < 0) ++behind;
      }
      if (behind == 0)
        p.add(fp, "solid outside the domain: the plane's material (behind it) does not reach into the domain " +
                      vecText(s.domainMin, D) + " .. " + vecText(s.domainMax, D));
    }
    // a moving solid's surface stays within the same bound over the run: the corners of its
    // bounds at the pose of every keyframe time and of 1000 times evenly over [0, end]
    const SolidDesc& sd = s.solids[i];
    if (sd.moves() && std::isfinite(s.endTime) && s.endTime > 0) {
      const Motion<D> m = sd.template motion<D>();
      std::vector<double> times;
      for (int k = 0; k <= 1000; ++k) times.push_back(s.endTime * k / 1000);
      for (const Signal* g : {&m.translation, &m.rotation}) {
        for (double t : g->times)
          if (t <= s.endTime) times.push_back(t);
        // and a sinusoid's first crest and trough: with a period that divides the step of the
        // even times, those may all fall on its zeros (amplitude 1 m, period 1e-4 s passed)
        if (g->kind == Signal::Kind::Sinusoid)
          for (const double target : {M_PI / 2, 3 * M_PI / 2}) {
            const double t =
                std::fmod(std::fmod(target - g->phase, 2 * M_PI) + 2 * M_PI, 2 * M_PI) / (2 * M_PI) * g->period;
            if (t <= s.endTime) times.push_back(t);
          }
      }
      for (double t : times) {
        const auto pose = m.pose(t);
        if (!b.bounded()) {
          // a moving plane: its material must still reach into the domain and leave room for the
          // fluid (a corner of the domain in front of it); the corners taken into its own frame
          int behind = 0;
          for (int c = 0; c < (1 << D); ++c) {
            Vec<D> x;
            for (int k = 0; k < D; ++k) x[k] = (c >> k) & 1 ? hi[k] : lo[k];
            if (solid.distance(Motion<D>::unplace(pose, x)) < 0) ++behind;
          }
          if (behind == 0 || behind == (1 << D)) {
            p.add(fp + "/motion", "the motion " +
                                      std::string(behind == 0 ? "takes the plane's material out of the domain"
                                                              : "makes the plane's material fill the domain") +
                                      ": at t = " + fmt(t) + " s, " +
                                      (behind == 0 ? "no corner of " : "every corner of ") + vecText(s.domainMin, D) +
                                      " .. " + vecText(s.domainMax, D) + " is behind it");
            break;
          }
          continue;
        }
        bool within = true;
        for (int c = 0; c < (1 << D) && within; ++c) {
          Vec<D> x;
          for (int k = 0; k < D; ++k) x[k] = (c >> k) & 1 ? b.max[k] : b.min[k];
          x = Motion<D>::place(pose, x);
          for (int k = 0; k < D; ++k) within = within && x[k] >= lo[k] - h && x[k] <= hi[k] + h;
        }
        if (!within) {
          p.add(fp + "/motion", "the motion leaves the domain: at t = " + fmt(t) +
                                    " s the solid's bounds reach beyond " + vecText(s.domainMin, D) + " .. " +
                                    vecText(s.domainMax, D) + " by more than the support radius " + fmt(h));
          break;
        }
      }
    }
  }
  s.blockParticlesInSolids.assign(s.fluids.size(), 0);
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    const auto& b = s.fluids[i];
    std::size_t n = 0, in = 0;
    auto count = [&](const Vec<D>& x) {
      ++n;
      if (!fluidPointFree<D>(solids, x, static_cast<Real>(s.particleSpacing))) ++in;
    };
    if (b.shape == FluidBlockDesc::Shape::Box)
      forEachBoxPoint<D>(vecOf<D>(b.min), vecOf<D>(b.max), static_cast<Real>(b.spacing), count);
    else if (b.shape == FluidBlockDesc::Shape::Solid)
      forEachSolidPoint<D>(*b.template solid<D>(), vecOf<D>(s.domainMin), static_cast<Real>(b.spacing), count);
    else
      forEachSpherePoint<D>(vecOf<D>(b.center), static_cast<Real>(b.radius), static_cast<Real>(b.spacing), count);
    s.blockParticlesInSolids[i] = in;
    if (n > 0 && in == n)
      p.add("/fluids/" + std::to_string(i),
            "fluid entirely inside solids: all " + std::to_string(n) + " particles of the block start inside /solids");
  }
  // a nozzle inside a solid would emit into it (the safety net then pushes each particle out)
  for (std::size_t e = 0; e < s.emitters.size(); ++e)
    for (std::size_t k = 0; k < solids.size(); ++k)
      if (solids[k].distance(vecOf<D>(s.emitters[e].position)) < 0) {
        p.add("/emitters/" + std::to_string(e) + "/position", "inside /solids/" + std::to_string(k) +
                                                                  ": the nozzle would emit into the solid, got " +
                                                                  vecText(s.emitters[e].position, D));
        break;
      }
}

void checkSolids(SceneDesc& s, Problems& p) {
  if (s.solids.empty()) return;
  if (s.dimension == 2)
    checkSolidsIn<2>(s, p);
  else
    checkSolidsIn<3>(s, p);
}

/// Checks that need every value to be valid first: particle counts, periodic lengths.
void checkCounts(const SceneDesc& s, Problems& p, const ReadState& st) {
  const auto counts = countBlockParticles(s);
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] == 0)
      p.add("/fluids/" + std::to_string(i),
            "empty fluid: the block holds no particle at spacing " + fmt(s.fluids[i].spacing));
  for (std::size_t i = 0; i < s.emitters.size(); ++i)
    if (emitterLayerSize(s, s.emitters[i]) == 0)
      p.add("/emitters/" + std::to_string(i) + "/radius",
            "too small: the nozzle holds no particle at spacing " + fmt(s.particleSpacing));
  // A periodic axis must hold two kernel supports (each particle sees one image across it).
  const double h = s.common.supportRadius;
  for (int k = 0; k < s.dimension; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (s.periodic[u] && st.domainOk && s.domainMax[u] - s.domainMin[u] < 2 * h)
      p.add("/boundary/periodic/" + std::to_string(k), "the domain must be at least 2 x /kernel/support_radius (" +
                                                           fmt(2 * h) + ") long on a periodic axis, got " +
                                                           fmt(s.domainMax[u] - s.domainMin[u]));
  }
}

/// The resolved scene, every key explicit: the parts as read, the parameter structs through
/// their visitors (keys the file gave keep the file's numbers).
std::string resolvedScene(SceneDesc& s, const json& doc) {
  const int dim = s.dimension;
  json r;
  r["name"] = s.name;
  r["description"] = s.description;
  r["dimension"] = dim;
  r["domain"] = {{"min", vecJson(s.domainMin, dim)}, {"max", vecJson(s.domainMax, dim)}};
  r["particle_spacing"] = s.particleSpacing;
  r["fluids"] = json::array();
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    const auto& b = s.fluids[i];
    json f;
    if (b.shape == FluidBlockDesc::Shape::Box) {
      f["shape"] = "box";
      f["min"] = vecJson(b.min, dim);
      f["max"] = vecJson(b.max, dim);
    } else if (b.shape == FluidBlockDesc::Shape::Solid) {
      f = doc.at("fluids").at(i);  // the polygon or mesh as written, as the solids are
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
    json f = {{"position", vecJson(e.position, dim)},
              {"direction", vecJson(e.direction, dim)},
              {"speed", e.speed},
              {"radius", e.radius},
              {"rate", e.rate},
              {"start", e.start}};
    if (std::isfinite(e.stop)) f["stop"] = e.stop;
    r["emitters"].push_back(f);
  }
  r["sinks"] = json::array();
  for (const auto& k : s.sinks) r["sinks"].push_back({{"min", vecJson(k.min, dim)}, {"max", vecJson(k.max, dim)}});
  if (!s.solids.empty()) {
    // as written, with the placement and `inside` defaults filled in (only in scenes that have
    // solids, so the resolved text of the others is unchanged)
    r["solids"] = json::array();
    for (const auto& src : doc.at("solids")) {
      json f = src;
      if (!f.contains("inside")) f["inside"] = "solid";
      if (!f.contains("translation")) f["translation"] = vecJson({}, dim);
      if (!f.contains("rotation")) f["rotation"] = json::object();
      if (!f["rotation"].contains("angle")) f["rotation"]["angle"] = 0;
      if (dim == 3 && !f["rotation"].contains("axis")) f["rotation"]["axis"] = {0, 0, 1};
      if (!f.contains("scale")) f["scale"] = 1;
      r["solids"].push_back(f);
    }
  }
  r["initial_pressure"] = s.hydrostaticStart ? "hydrostatic" : "none";
  r["solver"] = s.solver;
  {
    JsonParamWriter w(r, nullptr, doc, nullptr, dim);
    s.common.describe(w);
  }
  static const json kEmpty = json::object();
  auto section = [&](const std::string& name) { return doc.contains(name) ? &doc[name] : &kEmpty; };
  {
    json own = json::object();
    JsonParamWriter w(r, &own, doc, section(s.solver), dim);
    std::unique_ptr<SolverParams> copy = s.solverParams->clone();
    copy->describe(w);
    r[s.solver] = own;
  }
  {
    json b = {{"type", "box"}};
    JsonParamWriter w(r, &b, doc, section("boundary"), dim);
    s.walls.describe(w);
    json periodic = json::array();
    for (int k = 0; k < dim; ++k) periodic.push_back(s.periodic[static_cast<std::size_t>(k)]);
    b["periodic"] = periodic;
    r["boundary"] = b;
  }
  r["time"]["end"] = s.endTime;
  r["probes"] = {{"interval", s.probeInterval}, {"points", json::array()}};
  for (const auto& q : s.probes)
    r["probes"]["points"].push_back({{"name", q.name},
                                     {"type", choiceName(kProbeKinds, static_cast<int>(q.kind))},
                                     {"position", vecJson(q.position, dim)}});
  r["output"] = {{"fps", s.fps}, {"formats", s.formats}, {"fields", s.outputFields}, {"folder", s.outputFolder}};
  return r.dump(2);
}

}  // namespace

std::string_view defaultSceneText() {
  return kDefaultSceneJson;
}

SceneDesc parseScene(std::string_view text, const std::string& source, const std::vector<std::string>& overrides,
                     const std::string& defaultName, const std::filesystem::path& baseDir) {
  Problems duplicates;
  json doc = parseJson(text, source, duplicates);
  Problems p;
  for (const auto& ov : overrides) applyOverride(doc, ov, p);
  if (!p.list.empty()) throw SceneError(source + ": bad --set:", p.list);
  p.list = duplicates.list;

  SceneDesc s;
  ReadState st;
  {
    Obj root(p, &doc, "");
    if (!doc.is_object()) throw SceneError(source + ": invalid scene:", p.list);
    Sections sec(p, root);
    readHeader(root, s, p, defaultName);
    readDomain(root, s, p, st);
    s.particleSpacing = root.number("particle_spacing", 0, Range::positive(), true);
    readFluids(root, s, p, st, baseDir);
    readEmitters(root, s, p);
    readSinks(root, s, p);
    readProbes(root, s, p);
    s.hydrostaticStart = root.string("initial_pressure", "none", {"none", "hydrostatic"}) == "hydrostatic";
    readCommon(sec, s, p);
    buildFluidShapes(s, p, st);
    readSolids(root, s, p, baseDir);
    readSolver(root, sec, s, p);
    readBoundary(root, s, p);
    readTime(sec, s, p);
    readOutput(root, s, p);
    sec.finish();
  }
  const double tol = 1e-9 * (1 + std::abs(s.domainMax[0] - s.domainMin[0]));
  checkFluids(s, p, st, tol);
  checkEmittersSinksProbes(s, p, st, tol);
  if (p.list.empty()) checkSolids(s, p);
  if (p.list.empty()) checkCounts(s, p, st);
  if (!p.list.empty())
    throw SceneError(source + ": invalid scene (" + std::to_string(p.list.size()) + " problem" +
                         (p.list.size() == 1 ? "" : "s") + "):",
                     p.list);
  s.resolvedJson = resolvedScene(s, doc);
  return s;
}

SceneDesc loadSceneFile(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(st)) throw SceneError(file.string() + ": no such scene file");
  if (std::filesystem::is_directory(st)) throw SceneError(file.string() + ": is a folder, not a scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot open the scene file for reading");
  // read at most kMaxSceneBytes + 1: /dev/zero or a mistyped path to a large data file is not a
  // scene, and reading it whole would run out of memory (a pipe, <(...), is read as a file)
  constexpr std::size_t kMaxSceneBytes = std::size_t(64) << 20;
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= kMaxSceneBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw SceneError(file.string() + ": cannot read the scene file");
  if (text.size() > kMaxSceneBytes)
    throw SceneError(file.string() + ": larger than 64 MiB, not a scene file (a scene is a small JSON text)");
  return parseScene(text, file.string(), overrides, file.stem().string(), file.parent_path());
}

std::string sceneSolver(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::string solver = SceneDesc{}.solver;
  std::ifstream in(file, std::ios::binary);
  json doc = in ? json::parse(in, nullptr, /*allow_exceptions=*/false) : json();
  if (!doc.is_object()) return solver;
  Problems p;
  for (const auto& ov : overrides) applyOverride(doc, ov, p);
  if (doc.contains("solver") && doc["solver"].is_string()) solver = doc["solver"].get<std::string>();
  return solver;
}

}  // namespace sph
