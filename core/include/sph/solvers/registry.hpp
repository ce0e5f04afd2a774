#pragma once
// The solver registry: the one table that names solvers (core/src/solvers/registry.cpp). A
// scene's `"solver": "<name>"` picks an entry; its parameters are read from the scene's section
// of the same name through the entry's parameter struct; its factories build the solver for
// 2D or 3D. An unknown name is a scene error listing the known ones. Tests and plugins can add
// entries at run time with registerSolver().
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sph/params/param.hpp"
#include "sph/solvers/solver_base.hpp"

namespace sph {

/// A solver's own parameters with their type erased: the scene reader fills them through
/// describe(), the factory casts them back.
class SolverParams {
 public:
  virtual ~SolverParams() = default;
  virtual std::unique_ptr<SolverParams> clone() const = 0;
  virtual void describe(ParamVisitor& v) = 0;
  /// Rules between fields ("key: ..." each), given the common parameters they may depend on;
  /// the ranges are checked through describe().
  virtual std::vector<std::string> crossProblems(const CommonParams& common) const = 0;
  /// After a scene's section is read: the defaults that depend on another key's value, for the
  /// keys the section did not give (given(key)); e.g. WCSPH's density diffusion and shifting,
  /// which a scene that asks for density summation does not get unless it says so.
  virtual void completeDefaults(const std::function<bool(std::string_view)>& given) = 0;
};

/// SolverParams holding a parameter struct P (with describe(ParamVisitor&) and, optionally,
/// crossProblems() or crossProblems(const CommonParams&)).
template <class P>
class SolverParamsOf final : public SolverParams {
 public:
  SolverParamsOf() = default;
  explicit SolverParamsOf(const P& p) : value(p) {}
  std::unique_ptr<SolverParams> clone() const override { return std::make_unique<SolverParamsOf>(value); }
  void describe(ParamVisitor& v) override { value.describe(v); }
  std::vector<std::string> crossProblems(const CommonParams& common) const override {
    if constexpr (requires(const P& p) { p.crossProblems(common); })
      return value.crossProblems(common);
    else if constexpr (requires(const P& p) { p.crossProblems(); })
      return value.crossProblems();
    else
      return {};
  }
  void completeDefaults(const std::function<bool(std::string_view)>& given) override {
    if constexpr (requires(P & p) { p.completeDefaults(given); }) value.completeDefaults(given);
  }
  P value{};
};

struct SolverEntry {
  std::string name;      ///< the scene's `solver` value and the key of its parameter section
  std::string title;     ///< one line: the method and its paper
  bool builtIn = false;  ///< in the table of registry.cpp (else added by registerSolver)
  std::function<std::unique_ptr<SolverParams>()> defaults;
  std::function<std::unique_ptr<Solver<2>>(const SolverSetup<2>&, const SolverParams&)> make2;
  std::function<std::unique_ptr<Solver<3>>(const SolverSetup<3>&, const SolverParams&)> make3;

  template <int D>
  std::unique_ptr<Solver<D>> make(const SolverSetup<D>& setup, const SolverParams& params) const {
    if constexpr (D == 2)
      return make2(setup, params);
    else
      return make3(setup, params);
  }
};

/// An entry for a solver class template S<D> constructed as S<D>(setup, const P&).
template <template <int> class S, class P>
SolverEntry makeSolverEntry(std::string name, std::string title) {
  SolverEntry e;
  e.name = std::move(name);
  e.title = std::move(title);
  // a scene's defaults: P::sceneDefaults() where P has one (the configuration its measurements
  // chose), else P's own member defaults
  e.defaults = []() -> std::unique_ptr<SolverParams> {
    if constexpr (requires { P::sceneDefaults(); })
      return std::make_unique<SolverParamsOf<P>>(P::sceneDefaults());
    else
      return std::make_unique<SolverParamsOf<P>>();
  };
  e.make2 = [](const SolverSetup<2>& s, const SolverParams& p) -> std::unique_ptr<Solver<2>> {
    return std::make_unique<S<2>>(s, dynamic_cast<const SolverParamsOf<P>&>(p).value);
  };
  e.make3 = [](const SolverSetup<3>& s, const SolverParams& p) -> std::unique_ptr<Solver<3>> {
    return std::make_unique<S<3>>(s, dynamic_cast<const SolverParamsOf<P>&>(p).value);
  };
  return e;
}

/// Every registered solver: the built-in table, then the ones added by registerSolver().
const std::vector<SolverEntry>& solverRegistry();
/// The entry of this name, or nullptr.
const SolverEntry* findSolver(std::string_view name);
/// The known names for messages: "\"wcsph\", \"dfsph\"".
std::string knownSolverNames();
/// Adds an entry (a test's solver, a plugin). Throws std::invalid_argument if the name is taken.
void registerSolver(SolverEntry entry);

}  // namespace sph
