#pragma once
// What `sphkit run` does differently under mpirun (the SPH_MPI build only; docs/mpi.md): the
// simulation runs decomposed over the ranks (sph/mpi/zoltan_decomposition.hpp), every rank
// writes its piece of a .pvtu frame, rank 0 the other files (frames gathered from every rank,
// sorted by id) and prints; the other ranks are
// silent (their stdout and stderr go to /dev/null, except a fatal error of their own).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sph/io/frame_writers.hpp"
#include "sph/scene/simulation.hpp"

namespace sphkit::mpi {

/// This process's rank and the number of ranks (0 and 1 before start()).
int rank();
int size();
/// Starts MPI and Zoltan (MPI_Finalize when `stop()` runs or at exit); silences ranks > 0.
void start(int& argc, char**& argv);
void stop();
/// A fatal error of this rank on its own stderr (also on ranks > 0), then MPI_Abort(code).
[[noreturn]] void abort(const std::string& message, int code);

/// What keeps a scene from running decomposed, one "/json/path: ..." per problem (empty: it can).
std::vector<std::string> problems(sph::SimulationBase& sim);

/// The decomposition of one simulation (attached to its solver for the life of the object).
class Distributed {
 public:
  explicit Distributed(sph::SimulationBase& sim);
  ~Distributed();
  /// The frame of every rank's particles on rank 0, sorted by id (empty elsewhere). Collective.
  sph::FrameData frame() const;
  /// This rank's own particles as a frame, sorted by id (its piece of a .pvtu).
  sph::FrameData ownFrame() const;
  /// Waits for every rank (MPI_Barrier). Collective.
  static void barrier();
  /// Particles migrated between ranks so far (all ranks). Collective.
  std::uint64_t migrated() const;
  /// Partitions made again for an imbalance (numerics.rebalance_imbalance) so far (the same on
  /// every rank).
  std::uint64_t rebalances() const;
  /// True on every rank when `local` is true on one of them. Collective.
  static bool any(bool local);
  /// rank 0's value on every rank. Collective.
  static int fromRoot(int value);
  /// The message of the lowest rank whose `local` is not empty, on every rank ("" when none is).
  /// Collective.
  static std::string firstProblem(const std::string& local);

  /// Writes checkpoint `stem` into `dir`: every rank its owned particles and the run's state as a
  /// serial checkpoint (sph::writeCheckpoint) to rankFileName(stem, rank), then, once every file
  /// is in place, rank 0 the manifest manifestName(stem) (rank count, time, step, particles, the
  /// files), atomically: a checkpoint without its manifest is incomplete. A rank that cannot
  /// write stops the job (abort, exit 1). Returns the manifest's path. Collective.
  std::filesystem::path checkpoint(const std::filesystem::path& dir, const std::string& stem) const;
  /// Restores the checkpoint of `manifest` (written by checkpoint()) into the simulation: every
  /// rank reads its own file; with another rank count than the checkpoint's, the files are dealt
  /// out over the ranks (rank r reads files r, r + size(), ...). `manifest` may also be a
  /// checkpoint of the serial build (a whole run's particles, which rank 0 keeps). The first
  /// exchange partitions the particles again. Returns "" or the problem, the same on every rank.
  /// Collective.
  std::string resume(const std::filesystem::path& manifest);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphkit::mpi
