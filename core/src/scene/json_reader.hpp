#pragma once
// Reading JSON scene objects with strict types, ranges and JSON-path messages (private to the
// scene loader). Obj reads the keys of one object and reports the ones never asked for as
// unknown; JsonParamReader reads a parameter struct through its describe() visitor, and
// JsonParamWriter writes one back into the resolved scene.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/params/param.hpp"
#include "sph/scene/scene.hpp"

namespace sph::scene_json {

using nlohmann::json;

inline std::string fmt(double v) {
  return formatNumber(v);
}

inline std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case json::value_t::string:
      return "string " + v.dump();
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "number " + v.dump();
  }
}

class Problems {
 public:
  void add(const std::string& path, const std::string& msg) {
    list.push_back((path.empty() ? "/" : path) + ": " + msg);
  }
  std::size_t size() const { return list.size(); }
  std::vector<std::string> list;
};

/// The rule text of a range with its note: "> 0", ">= 0 (0: automatic)".
inline std::string ruleText(const Range& r, std::string_view note = {}) {
  std::string t = r.text();
  if (!note.empty()) t += " " + std::string(note);
  return t;
}

/// Reads the keys of one JSON object, checking types and ranges; finish() reports the keys
/// that were never asked for as unknown. Every number must also fit the particle data's float
/// type (a value that overflows it is refused here, not found as infinity deep in a stage).
class Obj {
 public:
  Obj(Problems& p, const json* j, std::string path) : p_(p), j_(j), path_(std::move(path)) {
    if (j_ && !j_->is_object()) {
      p_.add(path_.empty() ? "/" : path_, "must be an object, got " + describe(*j_));
      j_ = nullptr;
    }
  }
  ~Obj() { finish(); }
  Obj(const Obj&) = delete;
  Obj& operator=(const Obj&) = delete;

  std::string path(const std::string& key) const { return path_ + "/" + key; }
  const std::string& path() const { return path_; }
  bool present() const { return j_ != nullptr; }
  const json* get(const std::string& key) {
    used_.insert(key);
    if (!j_) return nullptr;
    auto it = j_->find(key);
    return it == j_->end() ? nullptr : &*it;
  }
  bool has(const std::string& key) const { return j_ && j_->contains(key); }

  /// A number in r; `note` is appended to the rule in messages.
  double number(const std::string& key, double def, const Range& r, bool required = false, std::string_view note = {}) {
    const json* v = get(key);
    if (!v) {
      if (required && j_) p_.add(path(key), "is required (a number " + ruleText(r, note) + ")");
      return def;
    }
    return numberValue(*v, path(key), def, r, note);
  }
  double numberValue(const json& v, const std::string& at, double def, const Range& r, std::string_view note = {}) {
    if (!v.is_number()) {
      p_.add(at, "must be a number, got " + describe(v));
      return def;
    }
    const double x = v.get<double>();
    if (std::abs(x) > static_cast<double>(std::numeric_limits<Real>::max())) {
      p_.add(at, "must fit a " + std::to_string(8 * sizeof(Real)) + "-bit float (|x| <= " +
                     fmt(static_cast<double>(std::numeric_limits<Real>::max())) + "), got " + fmt(x));
      return def;
    }
    // a value a float stores as 0 or as a subnormal: 1e-50 passed "> 0" here and was 0 in the
    // solver, whose message named neither the key nor the cause
    if (x != 0 && std::abs(x) < static_cast<double>(std::numeric_limits<Real>::min())) {
      p_.add(at, "must be 0 or at least " + fmt(static_cast<double>(std::numeric_limits<Real>::min())) +
                     " in size to fit a " + std::to_string(8 * sizeof(Real)) + "-bit float, got " + fmt(x));
      return def;
    }
    if (!r.contains(x)) p_.add(at, "must be " + ruleText(r, note) + ", got " + fmt(x));
    return x;
  }
  int integer(const std::string& key, int def, const Range& r) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_number_integer()) {
      p_.add(path(key), "must be an integer, got " + describe(*v));
      return def;
    }
    // (an integer above the largest signed one, 2^64 - 1, read as signed would be -1)
    const bool big = v->is_number_unsigned();
    const double x = big ? static_cast<double>(v->get<unsigned long long>()) : static_cast<double>(v->get<long long>());
    const std::string text = big ? std::to_string(v->get<unsigned long long>()) : std::to_string(v->get<long long>());
    if (!r.contains(x))
      p_.add(path(key), "must be " + r.text() + ", got " + text);
    else if (!(x >= -2147483648.0 && x <= 2147483647.0))
      p_.add(path(key), "must fit a 32-bit integer, got " + text);
    const double lo = std::max(r.lo, -2e9), hi = std::min(r.hi, 2e9);
    return static_cast<int>(std::clamp<double>(x, lo, hi));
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
  /// One of the names of `choices` (def when absent or not one of them, the problem recorded):
  /// its value.
  int choice(const std::string& key, int def, std::span<const Choice> choices) {
    std::vector<std::string> names;
    for (const Choice& c : choices) names.emplace_back(c.name);
    const std::string name = string(key, std::string(choiceName(choices, def)), names);
    for (const Choice& c : choices)
      if (c.name == name) return c.value;
    return def;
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
      const auto u = static_cast<std::size_t>(k);
      out[u] = numberValue((*v)[u], path(key) + "/" + std::to_string(k), def[u], r);
    }
    return out;
  }
  /// An array of exactly `dim` booleans.
  std::array<bool, 3> flags(const std::string& key, int dim, const std::array<bool, 3>& def) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_array() || v->size() != static_cast<std::size_t>(dim)) {
      p_.add(path(key), "must be an array of " + std::to_string(dim) + " booleans (one per axis), got " +
                            (v->is_array() ? std::to_string(v->size()) + " elements" : describe(*v)));
      return def;
    }
    std::array<bool, 3> out = def;
    for (int k = 0; k < dim; ++k) {
      const json& e = (*v)[static_cast<std::size_t>(k)];
      if (!e.is_boolean())
        p_.add(path(key) + "/" + std::to_string(k), "must be true or false, got " + describe(e));
      else
        out[static_cast<std::size_t>(k)] = e.get<bool>();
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

/// The objects of a scene that parameter structs read from: the root, the top-level sections
/// by name (created on first use), and the "own" section of the struct being read.
class Sections {
 public:
  Sections(Problems& p, Obj& root) : p_(p), root_(root) {}
  /// The section named in a ParamInfo: "." the root, "" the own one, else a top-level object.
  Obj& at(std::string_view section, Obj* own) {
    if (section == ".") return root_;
    if (section.empty()) return own ? *own : root_;
    const std::string name(section);
    auto it = objs_.find(name);
    if (it == objs_.end()) it = objs_.emplace(name, std::make_unique<Obj>(p_, root_.get(name), "/" + name)).first;
    return *it->second;
  }
  void finish() {
    for (auto& [name, o] : objs_) o->finish();
  }

 private:
  Problems& p_;
  Obj& root_;
  std::map<std::string, std::unique_ptr<Obj>> objs_;
};

/// Reads a parameter struct: each key from its section, with the struct's current values as
/// the defaults.
class JsonParamReader final : public ParamVisitor {
 public:
  JsonParamReader(Sections& sections, Obj* own, int dimension) : s_(sections), own_(own) { setDimension(dimension); }
  void real(const ParamInfo& i, Real& v) override {
    v = static_cast<Real>(obj(i).number(std::string(i.key), static_cast<double>(v), i.range, false, i.rangeNote));
  }
  void integer(const ParamInfo& i, int& v) override { v = obj(i).integer(std::string(i.key), v, i.range); }
  void boolean(const ParamInfo& i, bool& v) override { v = obj(i).boolean(std::string(i.key), v); }
  void choice(const ParamInfo& i, int& v, std::span<const Choice> choices) override {
    v = obj(i).choice(std::string(i.key), v, choices);
  }
  void vector(const ParamInfo& i, std::span<Real, 3> v) override {
    Vec3d def{};
    for (int k = 0; k < 3; ++k) def[static_cast<std::size_t>(k)] = static_cast<double>(v[static_cast<std::size_t>(k)]);
    const Vec3d got = obj(i).vec(std::string(i.key), dimension(), def, i.range);
    for (int k = 0; k < dimension(); ++k)
      v[static_cast<std::size_t>(k)] = static_cast<Real>(got[static_cast<std::size_t>(k)]);
  }
  void flags(const ParamInfo& i, std::span<bool, 3> v) override {
    const std::array<bool, 3> def{v[0], v[1], v[2]};
    const auto got = obj(i).flags(std::string(i.key), dimension(), def);
    for (int k = 0; k < 3; ++k) v[static_cast<std::size_t>(k)] = got[static_cast<std::size_t>(k)];
  }

 private:
  Obj& obj(const ParamInfo& i) { return s_.at(i.section, own_); }
  Sections& s_;
  Obj* own_;
};

/// A Real as the JSON number whose shortest decimal form reads back to the same Real (0.4f is
/// written 0.4, not 0.4000000059604645).
inline double realForJson(Real v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  *r.ptr = '\0';
  return std::strtod(b, nullptr);
}

/// Writes a parameter struct into the resolved scene (`own` is the struct's own section). A key
/// the scene gave is written as the scene wrote it (so the resolved scene keeps the file's
/// numbers, in double precision); the others with the struct's value.
class JsonParamWriter final : public ParamVisitor {
 public:
  JsonParamWriter(json& root, json* own, const json& sourceRoot, const json* sourceOwn, int dimension)
      : root_(root), own_(own), srcRoot_(sourceRoot), srcOwn_(sourceOwn) {
    setDimension(dimension);
  }
  void real(const ParamInfo& i, Real& v) override { put(i, realForJson(v)); }
  void integer(const ParamInfo& i, int& v) override { put(i, v); }
  void boolean(const ParamInfo& i, bool& v) override { put(i, v); }
  void choice(const ParamInfo& i, int& v, std::span<const Choice> c) override { put(i, std::string(choiceName(c, v))); }
  void vector(const ParamInfo& i, std::span<Real, 3> v) override {
    json a = json::array();
    for (int k = 0; k < dimension(); ++k) a.push_back(realForJson(v[static_cast<std::size_t>(k)]));
    put(i, a);
  }
  void flags(const ParamInfo& i, std::span<bool, 3> v) override {
    json a = json::array();
    for (int k = 0; k < dimension(); ++k) a.push_back(v[static_cast<std::size_t>(k)]);
    put(i, a);
  }

 private:
  void put(const ParamInfo& i, json value) {
    const std::string key(i.key);
    const json* src = source(i);
    if (src && src->is_object() && src->contains(key)) value = (*src)[key];
    target(i)[key] = std::move(value);
  }
  json& target(const ParamInfo& i) {
    if (i.section == ".") return root_;
    if (i.section.empty()) return own_ ? *own_ : root_;
    return root_[std::string(i.section)];
  }
  const json* source(const ParamInfo& i) const {
    if (i.section == ".") return &srcRoot_;
    if (i.section.empty()) return srcOwn_ ? srcOwn_ : &srcRoot_;
    const auto it = srcRoot_.find(std::string(i.section));
    return it == srcRoot_.end() ? nullptr : &*it;
  }
  json& root_;
  json* own_;
  const json& srcRoot_;
  const json* srcOwn_;
};

}  // namespace sph::scene_json
