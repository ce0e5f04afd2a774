#include "mpi_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "sph/mpi/zoltan_decomposition.hpp"

namespace sphkit::mpi {

namespace {
std::unique_ptr<sph::mpi::Session> gSession;
int gErrFd = 2;  // this rank's own stderr, kept for fatal errors
}  // namespace

int rank() {
  return gSession ? gSession->rank() : 0;
}
int size() {
  return gSession ? gSession->size() : 1;
}

void start(int& argc, char**& argv) {
  gSession = std::make_unique<sph::mpi::Session>(argc, argv);
  std::atexit(stop);
  if (gSession->rank() != 0) {
    gErrFd = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      std::fflush(stdout);
      std::fflush(stderr);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::close(null);
    }
  }
}

void stop() {
  gSession.reset();
}

void abort(const std::string& message, int code) {
  const std::string line = "sphkit (rank " + std::to_string(rank()) + "): " + message + "\n";
  if (::write(gErrFd, line.data(), line.size()) < 0) {
  }
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

std::vector<std::string> problems(sph::SimulationBase& sim, bool checkpoints, bool resume) {
  const sph::SceneDesc& s = sim.scene();
  std::vector<std::string> p;
  const std::string later = " (not supported with MPI yet, docs/mpi.md)";
  if (!s.emitters.empty()) p.push_back("/emitters: emitters" + later);
  if (!s.sinks.empty()) p.push_back("/sinks: sinks" + later);
  if (!s.probes.empty()) p.push_back("/probes: probes" + later);
  for (int k = 0; k < s.dimension; ++k)
    if (s.periodic[static_cast<std::size_t>(k)])
      p.push_back("/domain/periodic/" + std::to_string(k) + ": periodic axes" + later);
  // what the solver itself cannot run decomposed (WCSPH: particle shifting)
  sph::withDimension(sim, [&](auto& S) {
    // (periodic axes are reported above, at /domain/periodic)
    if (const std::string why = S.solver().decompositionProblem(); !why.empty() && why != "periodic axes")
      p.push_back("/" + s.solver + (why.find(':') != std::string::npos ? "/" : ": ") + why + later);
    const auto& P = S.particles();
    for (std::size_t i = 0; i < s.outputFields.size(); ++i) {
      bool scratch = false;
      for (const auto& f : P.scalarFields())
        scratch = scratch || (f->name == s.outputFields[i] && f->role == sph::FieldRole::Scratch);
      for (const auto& f : P.vectorFields())
        scratch = scratch || (f->name == s.outputFields[i] && f->role == sph::FieldRole::Scratch);
      if (scratch)
        p.push_back("/output/fields/" + std::to_string(i) + ": \"" + s.outputFields[i] +
                    "\" is a scratch array, not gathered" + later);
    }
  });
  if (checkpoints) p.push_back("--checkpoint-every: checkpoints" + later);
  if (resume) p.push_back("--resume: resuming" + later);
  return p;
}

struct Distributed::Impl {
  sph::SimulationBase* sim = nullptr;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<2>> d2;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<3>> d3;
};

Distributed::Distributed(sph::SimulationBase& sim) : impl_(std::make_unique<Impl>()) {
  impl_->sim = &sim;
  sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    auto d = std::make_unique<sph::mpi::ZoltanDecomposition<D>>(MPI_COMM_WORLD);
    s.solver().setDecomposition(d.get());
    if constexpr (D == 2)
      impl_->d2 = std::move(d);
    else
      impl_->d3 = std::move(d);
  });
}

Distributed::~Distributed() {
  sph::withDimension(*impl_->sim, [&](auto& s) { s.solver().setDecomposition(nullptr); });
}

sph::FrameData Distributed::frame() const {
  auto& sim = *impl_->sim;
  return sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    const sph::ParticleSet<D> all = [&] {
      if constexpr (D == 2)
        return impl_->d2->gather(s.particles());
      else
        return impl_->d3->gather(s.particles());
    }();
    if (rank() != 0) return sph::FrameData{};
    return sph::frameOf(all, s.time(), sim.scene().outputFields);
  });
}

std::uint64_t Distributed::migrated() const {
  unsigned long long local = impl_->d2 ? impl_->d2->exportedTotal() : impl_->d3->exportedTotal(), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

bool Distributed::any(bool local) {
  int in = local ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out != 0;
}

int Distributed::fromRoot(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

}  // namespace sphkit::mpi
