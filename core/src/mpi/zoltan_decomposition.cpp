#include "sph/mpi/zoltan_decomposition.hpp"

#include <zoltan.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sph::mpi {

namespace {

void check(int rc, const char* what) {
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN) throw std::runtime_error(std::string("Zoltan: ") + what + " failed");
}

// 64-bit particle ids as two 32-bit Zoltan id words (ZOLTAN_ID_TYPE is 32-bit on Debian)
constexpr int kGidWords = 2;
void putGid(ZOLTAN_ID_PTR g, ParticleId id) {
  g[0] = static_cast<ZOLTAN_ID_TYPE>(id & 0xffffffffu);
  g[1] = static_cast<ZOLTAN_ID_TYPE>(id >> 32);
}

// MPI tags of the plans
constexpr int kTagHaloCreate = 7101, kTagHaloSend = 7102, kTagRefresh = 7103;

}  // namespace

// --- Session ---------------------------------------------------------------------------------

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  float version = 0;
  if (Zoltan_Initialize(argc, argv, &version) != ZOLTAN_OK) {
    MPI_Finalize();
    throw std::runtime_error("Zoltan_Initialize failed");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  MPI_Finalize();
}

// --- Zoltan callbacks ------------------------------------------------------------------------

template <int D>
struct ZoltanDecomposition<D>::Impl {
  Zoltan_Struct* zz = nullptr;
  ParticleSet<D>* P = nullptr;
  std::size_t recordBytes = 0;      // one particle's State arrays, packed
  ZOLTAN_COMM_OBJ* plan = nullptr;  // halo plan of the last exchange
  std::vector<int> sendIndex;       // owned particle of each ghost sent
  std::vector<int> sendTo;          // its rank
  std::size_t ghostBegin = 0;       // first ghost in the set
  std::vector<char> sendBuf, recvBuf;
  bool cuts = false;         // a partition has been computed (cut tree kept)
  std::vector<Box> regions;  // per rank: the bounding box of its owned particles

  ~Impl() {
    if (plan) Zoltan_Comm_Destroy(&plan);
    if (zz) Zoltan_Destroy(&zz);
  }

  std::size_t computeRecordBytes() const {
    std::size_t b = 0;
    P->forEachField([&](const char*, auto& v) { b += sizeof(typename std::decay_t<decltype(v)>::value_type); });
    return b;
  }
  void pack(std::size_t i, char* out) const {
    P->forEachField([&](const char*, auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      std::memcpy(out, &v[i], sizeof(T));
      out += sizeof(T);
    });
  }
  static void unpack(ParticleSet<D>& S, std::size_t i, const char* in) {
    S.forEachField([&](const char*, auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      std::memcpy(&v[i], in, sizeof(T));
      in += sizeof(T);
    });
  }

  static int numObj(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<int>(static_cast<Impl*>(data)->P->size());
  }
  static void objList(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int, float*, int* ierr) {
    const auto& S = *static_cast<Impl*>(data)->P;
    for (std::size_t i = 0; i < S.size(); ++i) {
      putGid(gids + kGidWords * i, S.id[i]);
      lids[i] = static_cast<ZOLTAN_ID_TYPE>(i);
    }
    *ierr = ZOLTAN_OK;
  }
  static int numGeom(void*, int* ierr) {
    *ierr = ZOLTAN_OK;
    return D;
  }
  static void geomMulti(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int dim, double* geom,
                        int* ierr) {
    const auto& S = *static_cast<Impl*>(data)->P;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k) geom[i * dim + k] = static_cast<double>(S.position[lids[i]][k]);
    *ierr = ZOLTAN_OK;
  }
  static void objSizeMulti(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR, int* bytes, int* ierr) {
    const int b = static_cast<int>(static_cast<Impl*>(data)->recordBytes);
    for (int i = 0; i < n; ++i) bytes[i] = b;
    *ierr = ZOLTAN_OK;
  }
  static void packMulti(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int*, int*, int* idx, char* buf,
                        int* ierr) {
    const auto& self = *static_cast<Impl*>(data);
    for (int i = 0; i < n; ++i) self.pack(lids[i], buf + idx[i]);
    *ierr = ZOLTAN_OK;
  }
  // between packing and unpacking: the exported particles leave (the others keep their order)
  static void midMigrate(void* data, int, int, int, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR, int*, int*, int nExport,
                         ZOLTAN_ID_PTR, ZOLTAN_ID_PTR exportLids, int*, int*, int* ierr) {
    auto& S = *static_cast<Impl*>(data)->P;
    std::vector<std::size_t> gone(static_cast<std::size_t>(nExport));
    for (int i = 0; i < nExport; ++i) gone[static_cast<std::size_t>(i)] = exportLids[i];
    S.removeIndices(gone);
    *ierr = ZOLTAN_OK;
  }
  static void unpackMulti(void* data, int, int n, ZOLTAN_ID_PTR, int*, int* idx, char* buf, int* ierr) {
    auto& S = *static_cast<Impl*>(data)->P;
    const std::size_t base = S.size();
    S.resize(base + static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) unpack(S, base + static_cast<std::size_t>(i), buf + idx[i]);
    *ierr = ZOLTAN_OK;
  }
};

// --- ZoltanDecomposition ---------------------------------------------------------------------

template <int D>
ZoltanDecomposition<D>::ZoltanDecomposition(MPI_Comm comm) : comm_(comm), impl_(std::make_unique<Impl>()) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  Zoltan_Struct* zz = Zoltan_Create(comm_);
  if (!zz) throw std::runtime_error("Zoltan_Create failed");
  impl_->zz = zz;
  const std::string gidWords = std::to_string(kGidWords);
  const char* params[][2] = {
      {"DEBUG_LEVEL", "0"},
      {"LB_METHOD", "RCB"},
      {"NUM_GID_ENTRIES", gidWords.c_str()},
      {"NUM_LID_ENTRIES", "1"},
      {"OBJ_WEIGHT_DIM", "0"},
      {"RETURN_LISTS", "EXPORT"},  // Zoltan_Migrate works out the imports
      {"KEEP_CUTS", "1"},          // for Point_Assign and RCB_Box
      {"RCB_REUSE", "1"},          // a repartition starts from the previous cuts
      {"AVERAGE_CUTS", "1"},       // a cut halfway between the particles on either side
      {"RCB_LOCK_DIRECTIONS", "1"},
      {"REMAP", "0"},  // part r is rank r, whatever the data's current place
  };
  for (const auto& p : params) check(Zoltan_Set_Param(zz, p[0], p[1]), p[0]);
  Impl* I = impl_.get();
  check(Zoltan_Set_Num_Obj_Fn(zz, &Impl::numObj, I), "callbacks");
  check(Zoltan_Set_Obj_List_Fn(zz, &Impl::objList, I), "callbacks");
  check(Zoltan_Set_Num_Geom_Fn(zz, &Impl::numGeom, I), "callbacks");
  check(Zoltan_Set_Geom_Multi_Fn(zz, &Impl::geomMulti, I), "callbacks");
  check(Zoltan_Set_Obj_Size_Multi_Fn(zz, &Impl::objSizeMulti, I), "callbacks");
  check(Zoltan_Set_Pack_Obj_Multi_Fn(zz, &Impl::packMulti, I), "callbacks");
  check(Zoltan_Set_Mid_Migrate_PP_Fn(zz, &Impl::midMigrate, I), "callbacks");
  check(Zoltan_Set_Unpack_Obj_Multi_Fn(zz, &Impl::unpackMulti, I), "callbacks");
}

template <int D>
ZoltanDecomposition<D>::~ZoltanDecomposition() = default;

template <int D>
void ZoltanDecomposition<D>::attach(ParticleSet<D>& P) {
  // every rank built the same particles: rank 0 keeps them, the first exchange distributes
  global_ = P.size();
  if (rank_ != 0) P.resize(0);
  owned_ = P.size();
  ghosts_ = 0;
  repartition_ = true;
}

template <int D>
std::size_t ZoltanDecomposition<D>::adopt(ParticleSet<D>& P) {
  unsigned long long local = P.size(), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
  global_ = static_cast<std::size_t>(total);
  owned_ = P.size();
  ghosts_ = 0;
  repartition_ = true;
  return global_;
}

template <int D>
Box ZoltanDecomposition<D>::cutBox(int r) const {
  Box b;
  for (std::size_t k = 0; k < 3; ++k) {
    b.lo[k] = k < static_cast<std::size_t>(D) ? -DBL_MAX : 0.0;
    b.hi[k] = k < static_cast<std::size_t>(D) ? DBL_MAX : 0.0;
  }
  if (size_ == 1 || !impl_->cuts) return b;  // Zoltan gives zeros for a single part
  int ndim = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  check(Zoltan_RCB_Box(impl_->zz, r, &ndim, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]), "RCB_Box");
  for (std::size_t k = 0; k < static_cast<std::size_t>(D); ++k) b.lo[k] = lo[k], b.hi[k] = hi[k];
  return b;
}

template <int D>
Box ZoltanDecomposition<D>::region(int r) const {
  if (static_cast<std::size_t>(r) < impl_->regions.size()) return impl_->regions[static_cast<std::size_t>(r)];
  return cutBox(r);  // before the first exchange, or with one rank: everything
}

template <int D>
std::size_t ZoltanDecomposition<D>::exchange(ParticleSet<D>& P, Real h) {
  Impl& I = *impl_;
  I.P = &P;
  I.recordBytes = I.computeRecordBytes();
  if (I.plan) Zoltan_Comm_Destroy(&I.plan);
  I.sendIndex.clear();
  I.sendTo.clear();
  exported_ = 0;
  I.regions.clear();
  if (size_ == 1) {
    owned_ = P.size();
    ghosts_ = 0;
    global_ = owned_;
    I.ghostBegin = owned_;
    return owned_;
  }

  // 1. migration: a new partition, or the particles that left their box under the kept cuts
  const bool first = !I.cuts;  // the first partition distributes rank 0's particles: not counted
  auto partition = [&] {
    int changes = 0, ngid = 0, nlid = 0, nImp = 0, nExp = 0;
    ZOLTAN_ID_PTR iGid = nullptr, iLid = nullptr, eGid = nullptr, eLid = nullptr;
    int *iProc = nullptr, *iPart = nullptr, *eProc = nullptr, *ePart = nullptr;
    check(Zoltan_LB_Partition(I.zz, &changes, &ngid, &nlid, &nImp, &iGid, &iLid, &iProc, &iPart, &nExp, &eGid, &eLid,
                              &eProc, &ePart),
          "LB_Partition");
    I.cuts = true;
    repartition_ = false;
    exported_ += first ? 0 : static_cast<std::size_t>(nExp);
    const int rc = Zoltan_Migrate(I.zz, -1, nullptr, nullptr, nullptr, nullptr, nExp, eGid, eLid, eProc, ePart);
    Zoltan_LB_Free_Part(&iGid, &iLid, &iProc, &iPart);
    Zoltan_LB_Free_Part(&eGid, &eLid, &eProc, &ePart);
    check(rc, "Migrate");
  };
  // ownership by position under the cuts (after a partition too: a particle exactly on a cut
  // then belongs where Point_Assign puts it, which the halo relies on)
  auto assignByPosition = [&] {
    std::vector<ZOLTAN_ID_TYPE> gids, lids;
    std::vector<int> procs;
    for (std::size_t i = 0; i < P.size(); ++i) {
      double x[3] = {0, 0, 0};
      for (int k = 0; k < D; ++k) x[k] = static_cast<double>(P.position[i][k]);
      int proc = rank_;
      check(Zoltan_LB_Point_Assign(I.zz, x, &proc), "Point_Assign");
      if (proc == rank_) continue;
      const std::size_t e = procs.size();
      gids.resize(kGidWords * (e + 1));
      putGid(gids.data() + kGidWords * e, P.id[i]);
      lids.push_back(static_cast<ZOLTAN_ID_TYPE>(i));
      procs.push_back(proc);
    }
    std::vector<int> parts = procs;
    exported_ += procs.size();
    check(Zoltan_Migrate(I.zz, -1, nullptr, nullptr, nullptr, nullptr, static_cast<int>(procs.size()), gids.data(),
                         lids.data(), procs.data(), parts.data()),
          "Migrate");
  };
  const bool partitioned = repartition_ || first;
  if (partitioned) partition();
  assignByPosition();
  {
    unsigned long long local = P.size(), total = 0;
    MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
    global_ = static_cast<std::size_t>(total);
  }
  if (rebalanceImbalance_ > 0 && !partitioned) {
    // rebalancing: the ranks' owned particles after the migration against their mean; every
    // rank takes the same decision
    unsigned long long local = P.size(), most = 0;
    MPI_Allreduce(&local, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm_);
    const double mean = static_cast<double>(global_) / size_;
    if (static_cast<double>(most) > rebalanceImbalance_ * mean) {
      ++rebalances_;
      partition();
      assignByPosition();
    }
  }
  owned_ = P.size();
  exportedTotal_ += exported_;

  // 2. halo: every owned particle within the ghost radius of another rank's region, the bounding
  // box of that rank's owned particles: exactly what its neighbour sums need, and sound where
  // Zoltan's boxes are not (with an empty part, 2 particles on 3 ranks, Zoltan_RCB_Box returned
  // the inverted box [8.99e307, 0.05] along x for a part, and the halo of those boxes lost a pair)
  {
    double mine[6];
    for (int k = 0; k < 3; ++k) mine[k] = k < D ? HUGE_VAL : 0.0, mine[3 + k] = k < D ? -HUGE_VAL : 0.0;
    for (std::size_t i = 0; i < owned_; ++i)
      for (int k = 0; k < D; ++k) {
        const double v = static_cast<double>(P.position[i][k]);
        mine[k] = std::min(mine[k], v);
        mine[3 + k] = std::max(mine[3 + k], v);
      }
    std::vector<double> all(6 * static_cast<std::size_t>(size_));
    MPI_Allgather(mine, 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, comm_);
    I.regions.resize(static_cast<std::size_t>(size_));
    for (std::size_t r = 0; r < I.regions.size(); ++r)
      for (std::size_t k = 0; k < 3; ++k) I.regions[r].lo[k] = all[6 * r + k], I.regions[r].hi[k] = all[6 * r + 3 + k];
  }
  const double rq = haloDepth_ * Decomposition<D>::ghostRadius(h), rq2 = rq * rq;
  for (std::size_t i = 0; i < owned_; ++i)
    for (int r = 0; r < size_; ++r)
      if (r != rank_ && I.regions[static_cast<std::size_t>(r)].template distance2<D>(P.position[i], period_) <= rq2) {
        I.sendIndex.push_back(static_cast<int>(i));
        I.sendTo.push_back(r);
      }
  int nRecv = 0;
  check(Zoltan_Comm_Create(&I.plan, static_cast<int>(I.sendTo.size()), I.sendTo.data(), comm_, kTagHaloCreate, &nRecv),
        "Comm_Create");
  ghosts_ = static_cast<std::size_t>(nRecv);
  I.ghostBegin = owned_;
  // a ghost arrives with position, velocity, mass and id; the other arrays by refresh()
  struct Ghost {
    Vec<D> x, v;
    Real m;
    ParticleId id;
  };
  std::vector<Ghost> out(I.sendIndex.size()), in(ghosts_);
  for (std::size_t s = 0; s < out.size(); ++s) {
    const auto i = static_cast<std::size_t>(I.sendIndex[s]);
    out[s] = {P.position[i], P.velocity[i], P.mass[i], P.id[i]};
  }
  check(Zoltan_Comm_Do(I.plan, kTagHaloSend, reinterpret_cast<char*>(out.data()), static_cast<int>(sizeof(Ghost)),
                       reinterpret_cast<char*>(in.data())),
        "Comm_Do");
  P.resize(owned_ + ghosts_);
  for (std::size_t g = 0; g < ghosts_; ++g) {
    const std::size_t i = owned_ + g;
    P.position[i] = in[g].x;
    P.velocity[i] = in[g].v;
    P.mass[i] = in[g].m;
    P.id[i] = in[g].id;
  }
  return owned_;
}

template <int D>
void ZoltanDecomposition<D>::refreshBytes(void* data, std::size_t elementSize) {
  Impl& I = *impl_;
  if (size_ == 1 || !I.plan) return;
  auto* bytes = static_cast<char*>(data);
  I.sendBuf.resize(I.sendIndex.size() * elementSize);
  for (std::size_t s = 0; s < I.sendIndex.size(); ++s)
    std::memcpy(I.sendBuf.data() + s * elementSize, bytes + static_cast<std::size_t>(I.sendIndex[s]) * elementSize,
                elementSize);
  check(Zoltan_Comm_Do(I.plan, kTagRefresh, I.sendBuf.data(), static_cast<int>(elementSize),
                       bytes + I.ghostBegin * elementSize),
        "Comm_Do (refresh)");
}

template <int D>
void ZoltanDecomposition<D>::settleBytes(std::span<const Vec<D>> points, Real h, void* data, std::size_t elementSize) {
  const Impl& I = *impl_;
  if (size_ == 1 || I.regions.empty() || points.empty()) return;
  // the rank each point's value comes from: the lowest one whose region is within the ghost
  // radius (every rank finds the same from the regions of the last exchange)
  const double rq = Decomposition<D>::ghostRadius(h), rq2 = rq * rq;
  std::vector<int> from(points.size(), -1), bytes(static_cast<std::size_t>(size_), 0);
  for (std::size_t w = 0; w < points.size(); ++w)
    for (int r = 0; r < size_; ++r)
      if (I.regions[static_cast<std::size_t>(r)].template distance2<D>(points[w], period_) <= rq2) {
        from[w] = r;
        bytes[static_cast<std::size_t>(r)] += static_cast<int>(elementSize);
        break;
      }
  std::vector<int> displs(static_cast<std::size_t>(size_), 0);
  for (std::size_t r = 1; r < displs.size(); ++r) displs[r] = displs[r - 1] + bytes[r - 1];
  auto* values = static_cast<char*>(data);
  std::vector<char> mine, all(static_cast<std::size_t>(displs.back() + bytes.back()));
  mine.reserve(static_cast<std::size_t>(bytes[static_cast<std::size_t>(rank_)]));
  for (std::size_t w = 0; w < points.size(); ++w)
    if (from[w] == rank_) mine.insert(mine.end(), values + w * elementSize, values + (w + 1) * elementSize);
  MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), bytes.data(), displs.data(),
                 MPI_BYTE, comm_);
  std::vector<std::size_t> at(displs.begin(), displs.end());
  for (std::size_t w = 0; w < points.size(); ++w) {
    if (from[w] < 0) continue;
    std::size_t& a = at[static_cast<std::size_t>(from[w])];
    std::memcpy(values + w * elementSize, all.data() + a, elementSize);
    a += elementSize;
  }
}

template <int D>
Real ZoltanDecomposition<D>::maxAll(Real local) const {
  Real out = local;
  MPI_Allreduce(&local, &out, 1, sizeof(Real) == sizeof(float) ? MPI_FLOAT : MPI_DOUBLE, MPI_MAX, comm_);
  return out;
}

template <int D>
std::uint64_t ZoltanDecomposition<D>::minAll(std::uint64_t local) const {
  unsigned long long in = local, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, comm_);
  return out;
}

template <int D>
double ZoltanDecomposition<D>::sumAll(double local) const {
  // every rank adds the same values in rank order
  std::vector<double> all(static_cast<std::size_t>(size_));
  MPI_Allgather(&local, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_);
  double s = 0;
  for (double v : all) s += v;
  return s;
}

template <int D>
void ZoltanDecomposition<D>::recount(std::size_t owned) {
  unsigned long long local = owned, total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
  global_ = static_cast<std::size_t>(total);
}

template <int D>
ExactSum ZoltanDecomposition<D>::sumAll(const ExactSum& local) const {
  // integers: the order does not matter; rank order all the same
  const auto bits = static_cast<UInt128>(local.fixed);
  const std::uint64_t mine[3] = {static_cast<std::uint64_t>(bits), static_cast<std::uint64_t>(bits >> 64),
                                 local.overflow};
  std::vector<std::uint64_t> all(3 * static_cast<std::size_t>(size_));
  MPI_Allgather(mine, 3, MPI_UINT64_T, all.data(), 3, MPI_UINT64_T, comm_);
  ExactSum s;
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r) {
    ExactSum part;
    part.fixed = static_cast<Int128>((static_cast<UInt128>(all[3 * r + 1]) << 64) | all[3 * r]);
    part.overflow = all[3 * r + 2];
    s += part;
  }
  return s;
}

template <int D>
Real ZoltanDecomposition<D>::selectAll(std::span<const Real> values, std::uint64_t k) const {
  // Radix selection on the bit patterns (ordered like the values for non-negative reals), one
  // byte per round from the top: every round one all-reduce of a 256-bin histogram.
  using Bits = std::conditional_t<sizeof(Real) == 4, std::uint32_t, std::uint64_t>;
  std::vector<Bits> bits(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const Real v = values[i] == 0 ? Real(0) : values[i];  // -0 as +0
    std::memcpy(&bits[i], &v, sizeof(Real));
  }
  Bits prefix = 0, mask = 0;
  std::uint64_t rest = k;
  for (int shift = 8 * static_cast<int>(sizeof(Bits)) - 8; shift >= 0; shift -= 8) {
    unsigned long long hist[256] = {}, total[256] = {};
    for (const Bits b : bits)
      if ((b & mask) == prefix) ++hist[(b >> shift) & 0xffu];
    MPI_Allreduce(hist, total, 256, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
    unsigned bin = 0;
    while (bin < 255 && rest >= total[bin]) rest -= total[bin++];
    prefix |= static_cast<Bits>(bin) << shift;
    mask |= static_cast<Bits>(0xffu) << shift;
  }
  Real out;
  std::memcpy(&out, &prefix, sizeof(Real));
  return out;
}

template <int D>
ParticleSet<D> ZoltanDecomposition<D>::collect(const ParticleSet<D>& P, std::span<const std::size_t> indices, int root,
                                               std::span<const std::string> scratch) const {
  // root < 0: on every rank
  Impl& I = *impl_;
  I.P = const_cast<ParticleSet<D>*>(&P);
  ParticleSet<D> out(P);
  // a record: the State arrays (Impl::pack), then the scratch arrays asked for
  struct Extra {
    const char* data;  // P's array
    std::size_t bytes;
    bool vector;
    std::string name;
  };
  std::vector<Extra> extra;
  for (const auto& name : scratch) {
    for (const auto& f : P.scalarFields())
      if (f->name == name && f->role == FieldRole::Scratch)
        extra.push_back({reinterpret_cast<const char*>(f->data.data()), sizeof(Real), false, name});
    for (const auto& f : P.vectorFields())
      if (f->name == name && f->role == FieldRole::Scratch)
        extra.push_back({reinterpret_cast<const char*>(f->data.data()), sizeof(Vec<D>), true, name});
  }
  const std::size_t state = I.computeRecordBytes();
  std::size_t rec = state;
  for (const auto& e : extra) rec += e.bytes;
  std::vector<char> mine(indices.size() * rec);
  for (std::size_t s = 0; s < indices.size(); ++s) {
    char* p = mine.data() + s * rec;
    I.pack(indices[s], p);
    p += state;
    for (const auto& e : extra) {
      std::memcpy(p, e.data + indices[s] * e.bytes, e.bytes);
      p += e.bytes;
    }
  }
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  if (root < 0)
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  else
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm_);
  const bool here = root < 0 || rank_ == root;
  std::size_t total = 0;
  if (here)
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displs[r] = static_cast<int>(total);
      total += static_cast<std::size_t>(counts[r]);
    }
  std::vector<char> all(total);
  if (root < 0)
    MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, comm_);
  else
    MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, root, comm_);
  out.resize(0);
  if (!here) return out;
  const std::size_t n = total / rec;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) Impl::unpack(out, i, all.data() + i * rec);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return out.id[a] < out.id[b]; });
  out.reorder(order);
  // the scratch arrays straight into their places in id order (reorder() moves State arrays only)
  std::size_t at = state;
  for (const auto& e : extra) {
    char* to = e.vector ? reinterpret_cast<char*>(out.addVectorField(e.name, FieldRole::Scratch).data())
                        : reinterpret_cast<char*>(out.addScalarField(e.name, FieldRole::Scratch).data());
    for (std::size_t k = 0; k < n; ++k) std::memcpy(to + k * e.bytes, all.data() + order[k] * rec + at, e.bytes);
    at += e.bytes;
  }
  return out;
}

template <int D>
ParticleSet<D> ZoltanDecomposition<D>::gather(const ParticleSet<D>& P, int root,
                                              std::span<const std::string> scratch) const {
  std::vector<std::size_t> every(P.size());
  std::iota(every.begin(), every.end(), std::size_t(0));
  return collect(P, every, root, scratch);
}

template <int D>
ParticleSet<D> ZoltanDecomposition<D>::allGather(const ParticleSet<D>& P, std::span<const std::size_t> indices) const {
  return collect(P, indices, -1);
}

template class ZoltanDecomposition<2>;
template class ZoltanDecomposition<3>;

}  // namespace sph::mpi
