#pragma once
// Checkpoints: a versioned binary snapshot of a whole run, from which `sphkit run --resume`
// continues bit for bit as if it had never stopped.
//
// Layout (little-endian):
//   "SPHKCKPT"   8 bytes magic
//   u32 version (1), u32 dimension (2|3), u32 sizeof(Real), u32 0
//   u64 payload bytes, u64 FNV-1a 64-bit checksum of the payload
//   payload: the scene (resolved JSON, to check that a resume uses the same physics), the
//     clock (time, steps), the resolved stiffness, the next particle id, the run's counters
//     (frames, emitters, max compression), and every ParticleSet field in forEachField order.
// Reading checks all of it (magic, version, dimension, Real size, length, checksum, sizes,
// the scene, finite particle data) and throws CheckpointError with a clear message: a corrupt
// or truncated file never yields a crash or a silently wrong state.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "sph/scene/simulation.hpp"

namespace sph {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the command's run loop needs to continue, besides the simulation itself.
struct RunProgress {
  std::uint64_t nextFrame = 0;        ///< index of the next frame to write
  std::uint64_t checkpointsWritten = 0;
};

inline constexpr std::uint32_t kCheckpointVersion = 1;

template <int D>
std::string encodeCheckpoint(const Simulation<D>& sim, const RunProgress& progress);

/// Writes a checkpoint atomically.
void writeCheckpoint(const std::filesystem::path& file, const AnySimulation& sim, const RunProgress& progress);

/// Restores a checkpoint into `sim`, freshly built from the same scene. Throws CheckpointError.
RunProgress readCheckpoint(const std::filesystem::path& file, AnySimulation& sim);

}  // namespace sph
