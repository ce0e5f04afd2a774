// The Zoltan decomposition (sph/mpi/zoltan_decomposition.hpp) on the ranks this runs on
// (mpirun -n 1, 2, 3; label mpi): migration keeps every particle and every State array, ids stay
// unique, the ghosts are exactly the particles within the ghost radius of each rank's box (brute
// force over the gathered set), a particle exactly on a cut, an empty rank, and decomposed WCSPH
// steps bitwise equal to the same scene run undecomposed in this process.
//
// Every rank runs every test; the checks are non-fatal (EXPECT), so no rank leaves a test early
// and misses a collective call of the others.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include "sph/mpi/zoltan_decomposition.hpp"
#include "sph/scene/simulation.hpp"
#include "sph/solvers/solver_base.hpp"

namespace {

using sph::ParticleId;
using sph::Real;

int worldRank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int worldSize() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

/// Every rank's values of v, concatenated in rank order, on every rank.
template <class T>
std::vector<T> allGather(const std::vector<T>& v) {
  const int bytes = static_cast<int>(v.size() * sizeof(T));
  std::vector<int> counts(static_cast<std::size_t>(worldSize())), displs(counts.size());
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) displs[r] = total, total += counts[r];
  std::vector<T> out(static_cast<std::size_t>(total) / sizeof(T));
  MPI_Allgatherv(v.data(), bytes, MPI_BYTE, out.data(), counts.data(), displs.data(), MPI_BYTE, MPI_COMM_WORLD);
  return out;
}

/// A jittered lattice of n^D particles in [0, 1]^D with a registered State array "tag" = f(id),
/// the same on every rank (attach keeps rank 0's copy).
template <int D>
sph::ParticleSet<D> lattice(int n, std::vector<Real>** tag) {
  sph::ParticleSet<D> P;
  auto& t = P.addScalarField("tag", sph::FieldRole::State);
  const int count = D == 2 ? n * n : n * n * n;
  for (int c = 0; c < count; ++c) {
    sph::ParticleInit<D> p;
    int rest = c;
    for (int k = 0; k < D; ++k) {
      const int i = rest % n;
      rest /= n;
      // the jitter is a fixed function of the index: no two particles share a coordinate
      p.position[k] = (static_cast<Real>(i) + Real(0.5) + Real(0.3) * std::sin(Real(1.7) * c + k)) / n;
    }
    p.velocity = sph::Vec<D>(static_cast<Real>(c % 7));
    p.mass = Real(1) + static_cast<Real>(c % 5);
    P.add(p);
  }
  for (std::size_t i = 0; i < P.size(); ++i) t[i] = static_cast<Real>(P.id[i]) * Real(0.25) + Real(3);
  *tag = &t;
  return P;
}

struct Owned {
  sph::Vec<3> x{0};
  ParticleId id = 0;
  int rank = 0;
};

/// Checks the ghosts of the last exchange against brute force: the ghosts of this rank are
/// exactly the particles of other ranks within the ghost radius of its region (the bounding box
/// of its owned particles), with the owners' position, velocity and mass; every pair closer
/// than h (float test, as the neighbour search) with an owned particle is owned or a ghost here;
/// every owned particle lies in its own cut box. With `periodic`, axis 0 has period 1 (the
/// lattice's length): distances along it are the minimum image's.
template <int D>
void expectGhostsMatchBruteForce(const sph::mpi::ZoltanDecomposition<D>& dec, const sph::ParticleSet<D>& P, Real h,
                                 bool periodic = false, double depth = 1) {
  std::array<double, D> period{};
  if (periodic) period[0] = 1;
  const std::size_t owned = dec.ownedCount();
  EXPECT_EQ(P.size(), owned + dec.ghostCount());
  std::vector<Owned> mine(owned);
  for (std::size_t i = 0; i < owned; ++i) {
    for (int k = 0; k < D; ++k) mine[i].x[k] = P.position[i][k];
    mine[i].id = P.id[i];
    mine[i].rank = dec.rank();
    // Point_Assign's rank is the part whose cut box holds the position (closed boxes)
    EXPECT_EQ(dec.cutBox(dec.rank()).template distance2<D>(P.position[i]), 0.0) << "id " << P.id[i];
  }
  const std::vector<Owned> all = allGather(mine);
  const double rq = depth * sph::Decomposition<D>::ghostRadius(h);
  const sph::mpi::Box box = dec.region(dec.rank());
  std::vector<ParticleId> expected, got(P.id.begin() + static_cast<std::ptrdiff_t>(owned), P.id.end());
  for (const Owned& o : all) {
    sph::Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = o.x[k];
    // (the box distance written out here, the minimum image by hand: not Box::distance2)
    double d2 = 0;
    for (int k = 0; k < D; ++k) {
      auto along = [&](double v) {
        return v < box.lo[std::size_t(k)] ? box.lo[std::size_t(k)] - v : std::max(v - box.hi[std::size_t(k)], 0.0);
      };
      double d = along(x[k]);
      if (period[std::size_t(k)] > 0) d = std::min({d, along(x[k] - 1.0), along(x[k] + 1.0)});
      d2 += d * d;
    }
    if (o.rank != dec.rank() && d2 <= rq * rq) expected.push_back(o.id);
  }
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected) << "rank " << dec.rank();
  // every neighbour of an owned particle is here
  std::set<ParticleId> here(P.id.begin(), P.id.end());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < owned; ++i)
    for (const Owned& o : all) {
      sph::Vec<D> r;
      for (int k = 0; k < D; ++k) r[k] = P.position[i][k] - o.x[k];
      if (periodic) r[0] -= std::round(r[0]);  // the minimum image
      if (sph::dot<D>(r, r) < h * h) {
        ++pairs;
        EXPECT_TRUE(here.count(o.id)) << "neighbour " << o.id << " of " << P.id[i] << " missing on rank " << dec.rank();
      }
    }
  EXPECT_GT(pairs, owned);  // the lattice is dense enough that every particle has neighbours
  // ghost copies equal the owners' values: compare against the gathered owned set
  for (std::size_t g = owned; g < P.size(); ++g) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const Owned& o) { return o.id == P.id[g]; });
    ASSERT_NE(it, all.end());
    for (int k = 0; k < D; ++k) EXPECT_EQ(P.position[g][k], it->x[k]);
    EXPECT_EQ(P.mass[g], Real(1) + static_cast<Real>(P.id[g] % 5));
    EXPECT_EQ(P.velocity[g][0], static_cast<Real>(P.id[g] % 7));
  }
}

/// Count, unique ids 0..n-1 and the registered array after migrations.
template <int D>
void expectAllParticlesOnce(const sph::ParticleSet<D>& P, std::size_t owned, std::size_t n,
                            const std::vector<Real>& tag) {
  std::vector<ParticleId> ids(P.id.begin(), P.id.begin() + static_cast<std::ptrdiff_t>(owned));
  for (std::size_t i = 0; i < owned; ++i)
    EXPECT_EQ(tag[i], static_cast<Real>(P.id[i]) * Real(0.25) + Real(3)) << "tag of id " << P.id[i];
  std::vector<ParticleId> every = allGather(ids);
  std::sort(every.begin(), every.end());
  ASSERT_EQ(every.size(), n);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(every[i], i);
}

template <int D>
void migrationAndGhosts(int n, bool periodic = false, double depth = 1) {
  std::vector<Real>* tag = nullptr;
  sph::ParticleSet<D> P = lattice<D>(n, &tag);
  const std::size_t total = P.size();
  const Real h = Real(2.0) / n;
  sph::mpi::ZoltanDecomposition<D> dec;
  std::array<double, D> period{};
  if (periodic) period[0] = 1;
  dec.setPeriods(period);
  dec.setHaloDepth(depth);
  dec.attach(P);
  EXPECT_EQ(dec.globalCount(), total);
  std::uint64_t exported = 0;
  for (int round = 0; round < 6; ++round) {
    if (round == 3) dec.requestRepartition();  // a rebalance in the middle
    const std::size_t owned = dec.exchange(P, h);
    EXPECT_EQ(dec.globalCount(), total);
    expectAllParticlesOnce(P, owned, total, *tag);
    expectGhostsMatchBruteForce(dec, P, h, periodic, depth);
    if (round > 0) {
      const std::uint64_t e = dec.exportedCount();
      std::uint64_t sum = 0;
      MPI_Allreduce(&e, &sum, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
      exported += sum;
    }
    // drop the ghosts and move every particle (a turn about the centre in each coordinate
    // plane, whichever axes the cuts are on): many leave their box
    P.resize(owned);
    for (std::size_t i = 0; i < owned; ++i) {
      sph::Vec<D> c = P.position[i] - Real(0.5);
      const Real a = Real(0.35);
      for (int k = 0; k + 1 < D; ++k) {
        const Real u = c[k], w = c[k + 1];
        c[k] = std::cos(a) * u - std::sin(a) * w;
        c[k + 1] = std::sin(a) * u + std::cos(a) * w;
      }
      P.position[i] = c + Real(0.5);
      // periodic: back into [0, 1) along axis 0, as the wall model wraps a particle
      if (periodic) P.position[i][0] -= std::floor(P.position[i][0]);
    }
  }
  if (worldSize() > 1) EXPECT_GT(exported, 0u) << "the moves should have migrated particles";
}

TEST(ZoltanDecomposition, MigrationKeepsParticlesAndGhostsMatchBruteForce2D) {
  migrationAndGhosts<2>(24);
}

TEST(ZoltanDecomposition, MigrationKeepsParticlesAndGhostsMatchBruteForce3D) {
  migrationAndGhosts<3>(9);
}

// Periodic along x: the ranks at the two ends of the axis see each other across the seam.
TEST(ZoltanDecomposition, PeriodicGhostsMatchBruteForce2D) {
  migrationAndGhosts<2>(24, true);
}

TEST(ZoltanDecomposition, PeriodicGhostsMatchBruteForce3D) {
  migrationAndGhosts<3>(9, true);
}

// The halo of a scene with solids: every particle within 2 h of the region (and 2.5 h, PBF's).
TEST(ZoltanDecomposition, DeepHaloGhostsMatchBruteForce) {
  migrationAndGhosts<2>(24, true, 2);
  migrationAndGhosts<3>(9, false, 2.5);
}

// settle(): every rank gets, for each point, the value of the lowest rank whose region is within
// the ghost radius (brute force over the regions below), and a point no region is that close to
// keeps this rank's own value. Each rank's value names the rank and the point.
TEST(ZoltanDecomposition, SettleTakesTheLowestRankThatHoldsThePointsFluid) {
  std::vector<Real>* tag = nullptr;
  sph::ParticleSet<2> P = lattice<2>(20, &tag);
  const Real h = Real(0.1);
  sph::mpi::ZoltanDecomposition<2> dec;
  dec.attach(P);
  dec.exchange(P, h);
  // points on a grid over [-0.3, 1.3]^2: inside regions, between them, and far outside
  std::vector<sph::Vec<2>> points;
  for (int a = 0; a < 17; ++a)
    for (int b = 0; b < 17; ++b) points.emplace_back(Real(-0.3) + Real(0.1) * a, Real(-0.3) + Real(0.1) * b);
  struct Value {
    std::int32_t rank, point;
  };
  std::vector<Value> v(points.size());
  for (std::size_t w = 0; w < v.size(); ++w) v[w] = {dec.rank(), static_cast<std::int32_t>(w)};
  dec.settle(std::span<const sph::Vec<2>>(points), h, v);
  const double rq = sph::Decomposition<2>::ghostRadius(h);
  std::size_t far = 0, others = 0;
  for (std::size_t w = 0; w < v.size(); ++w) {
    int want = -1;
    for (int r = 0; r < worldSize() && want < 0; ++r) {
      const sph::mpi::Box b = dec.region(r);
      double d2 = 0;
      for (int k = 0; k < 2; ++k) {
        const double x = points[w][k],
                     d = x < b.lo[std::size_t(k)] ? b.lo[std::size_t(k)] - x : std::max(x - b.hi[std::size_t(k)], 0.0);
        d2 += d * d;
      }
      if (d2 <= rq * rq) want = r;
    }
    far += want < 0;
    others += want >= 0 && want != dec.rank();
    EXPECT_EQ(v[w].rank, want < 0 ? dec.rank() : want) << "point " << w;
    EXPECT_EQ(v[w].point, static_cast<std::int32_t>(w));
  }
  if (worldSize() > 1) {
    EXPECT_GT(far, 0u);     // some points keep their own value
    EXPECT_GT(others, 0u);  // and some come from another rank
  }
}

// numerics.rebalance_imbalance: all particles crowd into one corner, which one rank owns under
// the kept cuts; the exchange that migrates them there finds max/mean = ranks > 1.5 and
// partitions again, in the same exchange: counts even again, every particle once, sound ghosts.
TEST(ZoltanDecomposition, RebalancesWhenTheCountsDrift) {
  std::vector<Real>* tag = nullptr;
  sph::ParticleSet<2> P = lattice<2>(24, &tag);
  const std::size_t total = P.size();
  const Real h = Real(2.0) / 24;
  sph::mpi::ZoltanDecomposition<2> dec;
  dec.setRebalanceImbalance(1.5);
  dec.attach(P);
  auto most = [&](std::size_t owned) {
    unsigned long long local = owned, out = 0;
    MPI_Allreduce(&local, &out, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
    return static_cast<double>(out);
  };
  const double mean = static_cast<double>(total) / worldSize();
  std::size_t owned = dec.exchange(P, h);
  EXPECT_EQ(dec.rebalances(), 0u) << "the first partition is not a rebalance";
  // RCB balances to Zoltan's IMBALANCE_TOL, 1.1 by default
  EXPECT_LE(most(owned), 1.1 * mean);
  P.resize(owned);
  for (auto& x : P.position) x *= Real(0.2);  // into [0, 0.2]^2: one part of any cut tree
  owned = dec.exchange(P, Real(0.2) * h);
  const std::uint64_t want = worldSize() > 1 ? 1 : 0;
  EXPECT_EQ(dec.rebalances(), want);
  EXPECT_LE(most(owned), 1.1 * mean) << "RCB of the crowded particles should split them evenly";
  expectAllParticlesOnce(P, owned, total, *tag);
  expectGhostsMatchBruteForce(dec, P, Real(0.2) * h);
  // balanced now: the next exchange keeps the cuts
  P.resize(owned);
  owned = dec.exchange(P, Real(0.2) * h);
  EXPECT_EQ(dec.rebalances(), want);
  expectAllParticlesOnce(P, owned, total, *tag);
}

TEST(ZoltanDecomposition, ParticleExactlyOnACut) {
  if (worldSize() < 2) GTEST_SKIP() << "no cut with one rank";
  std::vector<Real>* tag = nullptr;
  sph::ParticleSet<2> P = lattice<2>(16, &tag);
  const std::size_t total = P.size();
  const Real h = Real(2.0) / 16;
  sph::mpi::ZoltanDecomposition<2> dec;
  dec.attach(P);
  std::size_t owned = dec.exchange(P, h);
  // a finite face of rank 0's cut box is a cut: the owner of id 0 puts it exactly there
  const sph::mpi::Box b = dec.cutBox(0);
  int axis = -1;
  double cut = 0;
  for (int k = 0; k < 2 && axis < 0; ++k)
    if (b.hi[static_cast<std::size_t>(k)] < 1e300) axis = k, cut = b.hi[static_cast<std::size_t>(k)];
  ASSERT_GE(axis, 0);
  const Real cutReal = static_cast<Real>(cut);
  P.resize(owned);
  const std::size_t at = P.indexOf(0);
  if (at < P.size()) {
    P.position[at] = sph::Vec<2>(Real(0.5));
    P.position[at][axis] = cutReal;
  }
  owned = dec.exchange(P, h);
  expectAllParticlesOnce(P, owned, total, *tag);
  expectGhostsMatchBruteForce(dec, P, h);
  // owned by exactly one rank, seen as a ghost by the box on the other side when the float
  // coordinate is the cut itself (boxes are closed: its distance to both is 0)
  const int ownsIt = P.indexOf(0) < owned ? 1 : 0;
  int owners = 0;
  MPI_Allreduce(&ownsIt, &owners, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(owners, 1);
  if (static_cast<double>(cutReal) == cut) {
    const int seen = P.indexOf(0) < P.size() ? 1 : 0;
    int ranksSeeing = 0;
    MPI_Allreduce(&seen, &ranksSeeing, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_GE(ranksSeeing, 2);
  }
}

TEST(ZoltanDecomposition, EmptyRank) {
  // fewer particles than ranks (with 3 ranks one has none), then all but one removed
  sph::ParticleSet<3> P;
  for (int i = 0; i < 2; ++i) {
    sph::ParticleInit<3> p;
    p.position = sph::Vec<3>(Real(0.1) + Real(0.05) * static_cast<Real>(i));
    p.mass = 1;
    P.add(p);
  }
  sph::mpi::ZoltanDecomposition<3> dec;
  dec.attach(P);
  const std::size_t owned = dec.exchange(P, Real(0.1));
  EXPECT_EQ(dec.globalCount(), 2u);
  const std::vector<ParticleId> ids = allGather(std::vector<ParticleId>(P.id.begin(), P.id.begin() + owned));
  EXPECT_EQ(std::set<ParticleId>(ids.begin(), ids.end()), (std::set<ParticleId>{0, 1}));
  const std::vector<std::size_t> counts = allGather(std::vector<std::size_t>{owned});
  if (worldSize() == 3) EXPECT_EQ(std::count(counts.begin(), counts.end(), std::size_t(0)), 1);
  // the two are 0.087 m apart: each is a ghost where the other lives
  const std::size_t local = P.size();
  const std::vector<std::size_t> present = allGather(std::vector<std::size_t>{local});
  if (worldSize() > 1 && owned > 0) EXPECT_EQ(local, 2u);
  EXPECT_GE(*std::max_element(present.begin(), present.end()), 2u);
  // reductions with an empty rank
  EXPECT_EQ(dec.maxAll(owned ? Real(5) : Real(0)), Real(5));
  EXPECT_EQ(dec.sumAll(static_cast<double>(owned)), 2.0);
}

TEST(ZoltanDecomposition, SelectAllIsTheExactKthValue) {
  // every rank holds a different share of the same 1,000 values
  std::vector<Real> everything;
  for (int i = 0; i < 1000; ++i) everything.push_back(static_cast<Real>((i * 7919) % 1000) * Real(0.001));
  std::vector<Real> mine;
  for (std::size_t i = 0; i < everything.size(); ++i)
    if (static_cast<int>(i % 5) % worldSize() == worldRank()) mine.push_back(everything[i]);
  sph::mpi::ZoltanDecomposition<2> dec;
  std::vector<Real> sorted = everything;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint64_t k : {0ull, 1ull, 500ull, 989ull, 999ull}) EXPECT_EQ(dec.selectAll(mine, k), sorted[k]) << k;
}

/// A scene run undecomposed and decomposed in this process: after `steps` steps every State
/// array, gathered by id, is bitwise the same.
template <int D>
void solverBitwise(const char* scene, const std::vector<std::string>& sets, int steps) {
  std::vector<std::string> overrides = sets;
  overrides.push_back("numerics.reorder_interval=0");  // the serial build's canonical order
  sph::AnySimulation serial = sph::loadSimulation(std::string(SPH_SCENES_DIR) + "/" + scene, overrides);
  sph::AnySimulation split = sph::loadSimulation(std::string(SPH_SCENES_DIR) + "/" + scene, overrides);
  auto& a = static_cast<sph::Simulation<D>&>(*serial);
  auto& b = static_cast<sph::Simulation<D>&>(*split);
  sph::mpi::ZoltanDecomposition<D> dec;
  b.solver().setDecomposition(&dec);
  const auto& wa = dynamic_cast<const sph::SolverBase<D>&>(a.solver());
  const auto& wb = dynamic_cast<const sph::SolverBase<D>&>(b.solver());
  for (int s = 0; s < steps; ++s) {
    const sph::StepInfo ia = a.step(), ib = b.step();
    EXPECT_EQ(ia.dt, ib.dt) << "step " << s;
    EXPECT_EQ(ia.maxCompression, ib.maxCompression) << "step " << s;
    EXPECT_EQ(ia.p99Compression, ib.p99Compression) << "step " << s;
    EXPECT_EQ(ia.maxSpeed, ib.maxSpeed) << "step " << s;
    // solids: every rank's loads (a sum over every boundary particle's force, each settled from
    // a rank that holds all the fluid around it) are the serial build's
    const auto la = a.solver().solidLoads(), lb = b.solver().solidLoads();
    ASSERT_EQ(la.size(), lb.size());
    for (std::size_t k = 0; k < la.size(); ++k) {
      EXPECT_EQ(la[k].force, lb[k].force) << "solid " << k << ", step " << s;
      EXPECT_EQ(la[k].torque, lb[k].torque) << "solid " << k << ", step " << s;
    }
  }
  EXPECT_EQ(b.particleCount(), a.particleCount());
  // and the boundary particles' pressure, density and force of the last step, which the frames
  // write (on every rank), and the safety net's count over all ranks
  const auto& A = wa.solidWalls();
  const auto& B = wb.solidWalls();
  ASSERT_EQ(A.size(), B.size());
  if (A.size() > 0) {
    EXPECT_EQ(std::memcmp(A.pressure.data(), B.pressure.data(), A.size() * sizeof(Real)), 0) << "solid pressure";
    EXPECT_EQ(std::memcmp(A.density.data(), B.density.data(), A.size() * sizeof(Real)), 0) << "solid density";
    EXPECT_EQ(std::memcmp(A.force.data(), B.force.data(), A.size() * sizeof(A.force[0])), 0) << "solid force";
    EXPECT_EQ(wa.solidPushbacks(), wb.solidPushbacks());
  }
  const sph::ParticleSet<D> all = dec.gather(b.particles());
  if (worldRank() == 0) {
    const auto& S = a.particles();
    ASSERT_EQ(all.size(), S.size());
    std::size_t fields = 0;
    S.forEachField([&](const char* name, const auto& v) {
      const sph::ParticleSet<D>& G = all;
      G.forEachField([&](const char* gname, const auto& w) {
        if constexpr (std::is_same_v<decltype(v), decltype(w)>)
          if (std::string(name) == gname) {
            ++fields;
            EXPECT_EQ(std::memcmp(v.data(), w.data(), v.size() * sizeof(v[0])), 0) << name << " differs";
          }
      });
    });
    EXPECT_GE(fields, 7u);
  }
  b.solver().setDecomposition(nullptr);
}

TEST(DecomposedWcsph, DamBreak2DBitwise) {
  solverBitwise<2>("dam_break_2d.json", {}, 60);
}

TEST(DecomposedWcsph, DamBreak2DContinuityDensityBitwise) {
  solverBitwise<2>("dam_break_2d.json", {"wcsph.density=\"continuity\"", "wcsph.density_diffusion=0.1"}, 60);
}

// Shifting reads the neighbours' positions after the move and their concentration gradients
// (the free-surface normal), and the "max" velocity scale is a reduction over all ranks.
TEST(DecomposedWcsph, DamBreak2DShiftingBitwise) {
  solverBitwise<2>("dam_break_2d.json",
                   {"wcsph.density=\"continuity\"", "wcsph.density_diffusion=0.1", "wcsph.shifting=\"lind\"",
                    "wcsph.shifting_velocity=\"max\"", "wcsph.shifting_coefficient=4"},
                   60);
  solverBitwise<2>("dam_break_2d.json", {"wcsph.shifting=\"lind\""}, 60);
}

TEST(DecomposedWcsph, DamBreak3DShiftingBitwise) {
  solverBitwise<3>("dam_break_3d.json",
                   {"particle_spacing=0.016", "kernel.support_radius=0.032", "wcsph.density=\"continuity\"",
                    "wcsph.density_diffusion=0.1", "wcsph.shifting=\"lind\"", "wcsph.shifting_velocity=\"max\""},
                   15);
}

TEST(DecomposedWcsph, DamBreak3DBitwise) {
  solverBitwise<3>("dam_break_3d.json", {"particle_spacing=0.016", "kernel.support_radius=0.032"}, 15);
}

// DFSPH: the neighbours' kappa and velocities refreshed in every Jacobi iteration, the mean
// errors that end the solves summed exactly (exact_sum.hpp), dt from the maxima of all ranks.
TEST(DecomposedDfsph, DamBreak2DBitwise) {
  solverBitwise<2>("dam_break_2d.json", {"solver=\"dfsph\"", "wcsph=null"}, 60);
}

TEST(DecomposedDfsph, DamBreak2DWithoutWarmStartOrDivergenceSolveBitwise) {
  solverBitwise<2>("dam_break_2d.json",
                   {"solver=\"dfsph\"", "wcsph=null", "dfsph.warm_start=false", "dfsph.divergence_solver=false"}, 40);
}

TEST(DecomposedDfsph, DamBreak3DBitwise) {
  solverBitwise<3>("dam_break_3d.json",
                   {"solver=\"dfsph\"", "wcsph=null", "particle_spacing=0.016", "kernel.support_radius=0.032"}, 15);
}

// PBF: the neighbours' lambda and corrected positions refreshed in every iteration, their
// density, velocity and vorticity before the passes after the solve.
TEST(DecomposedPbf, DamBreak2DBitwise) {
  solverBitwise<2>("dam_break_2d.json", {"solver=\"pbf\"", "wcsph=null"}, 60);
}

TEST(DecomposedPbf, DamBreak2DVorticityAndViscosityBitwise) {
  solverBitwise<2>("dam_break_2d.json",
                   {"solver=\"pbf\"", "wcsph=null", "pbf.vorticity=0.01", "pbf.viscosity=1e-3",
                    "pbf.artificial_pressure=0.1", "boundary.wall=\"no_slip\""},
                   40);
}

TEST(DecomposedPbf, DamBreak3DBitwise) {
  solverBitwise<3>("dam_break_3d.json",
                   {"solver=\"pbf\"", "wcsph=null", "particle_spacing=0.016", "kernel.support_radius=0.032"}, 15);
}

// Solids (docs/mpi.md, "Solids"): a halo two support radii deep, the boundary particles'
// values settled from a rank that holds all the fluid around them. The obstacle scene at half
// its resolution with its water moved onto the wedge (1,400 particles at 2.9 mm collapsing
// around it, so that the cuts between the ranks cross the wedge), with WCSPH (also continuity
// density), DFSPH and PBF (no-slip, viscous: the viscous reaction too); the rotating paddle (a
// moving solid; the tank cut to 0.4 m, so that RCB cuts across the paddle's height); SPHERIC
// Test 2's box obstacle in 3D with water around it. With a halo one support radius deep DFSPH's
// cases fail on 2 ranks and every obstacle case on 3; without the settling every case's loads
// differ on 2 ranks (checked by hand).
const std::vector<std::string> kOnTheWedge = {"particle_spacing=0.0028575", "kernel.support_radius=0.005715",
                                              "fluids.0.min=[0.12,0]", "fluids.0.max=[0.27,0.08]"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(DecomposedSolids, WcsphObstacle2DBitwise) {
  solverBitwise<2>("dam_break_obstacle_2d.json", kOnTheWedge, 60);
  solverBitwise<2>("dam_break_obstacle_2d.json",
                   with(kOnTheWedge, {"wcsph.density=\"continuity\"", "wcsph.density_diffusion=0.1"}), 40);
}

TEST(DecomposedSolids, DfsphObstacle2DBitwise) {
  solverBitwise<2>("dam_break_obstacle_2d.json", with(kOnTheWedge, {"solver=\"dfsph\"", "wcsph=null"}), 40);
}

TEST(DecomposedSolids, PbfObstacle2DBitwise) {
  solverBitwise<2>(
      "dam_break_obstacle_2d.json",
      with(kOnTheWedge, {"solver=\"pbf\"", "wcsph=null", "boundary.wall=\"no_slip\"", "pbf.viscosity=1e-3"}), 40);
}

TEST(DecomposedSolids, WcsphPaddle2DBitwise) {
  solverBitwise<2>("wave_paddle_2d.json",
                   {"domain.max=[0.4,0.6]", "fluids.0.max=[0.4,0.3]", "probes.points.0.position=[0.3,0]"}, 40);
}

TEST(DecomposedSolids, DfsphBoxObstacle3DBitwise) {
  solverBitwise<3>("spheric_test2_3d.json",
                   {"solver=\"dfsph\"", "wcsph=null", "particle_spacing=0.05", "kernel.support_radius=0.1",
                    "fluids.0.min=[0.5,0,0]", "fluids.0.max=[1.0,1.0,0.3]"},
                   15);
}

}  // namespace

int main(int argc, char** argv) {
  sph::mpi::Session session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (session.rank() != 0) {
    // one report, rank 0's; every rank's failures still count in the exit code
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int rc = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return worst;
}
