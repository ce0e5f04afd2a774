#include "sph/solvers/registry.hpp"

#include <stdexcept>

#include "sph/solvers/dfsph/dfsph_solver.hpp"
#include "sph/solvers/pbf/pbf_solver.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {

namespace {

std::vector<SolverEntry>& table() {
  // The built-in solvers: one line each.
  static std::vector<SolverEntry> t = {
      makeSolverEntry<WcsphSolver, WcsphParams>("wcsph",
                                                "weakly compressible SPH (Monaghan 1994; Becker & Teschner 2007)"),
      makeSolverEntry<DfsphSolver, DfsphParams>("dfsph", "divergence-free SPH (Bender & Koschier 2015, 2017)"),
      makeSolverEntry<PbfSolver, PbfParams>("pbf", "position-based fluids (Macklin & Mueller 2013)"),
  };
  static const bool marked = [] {
    for (auto& e : t) e.builtIn = true;
    return true;
  }();
  (void)marked;
  return t;
}

}  // namespace

const std::vector<SolverEntry>& solverRegistry() {
  return table();
}

const SolverEntry* findSolver(std::string_view name) {
  for (const auto& e : table())
    if (e.name == name) return &e;
  return nullptr;
}

std::string knownSolverNames() {
  std::string s;
  for (const auto& e : table()) s += (s.empty() ? "\"" : ", \"") + e.name + "\"";
  return s;
}

void registerSolver(SolverEntry entry) {
  if (entry.name.empty() || !entry.defaults || !entry.make2 || !entry.make3)
    throw std::invalid_argument("registerSolver: an entry needs a name, defaults and both factories");
  if (findSolver(entry.name))
    throw std::invalid_argument("registerSolver: \"" + entry.name + "\" is already registered");
  table().push_back(std::move(entry));
}

}  // namespace sph
