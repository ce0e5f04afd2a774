#pragma once
// Checkpoints: a versioned binary snapshot of a whole run, from which `sphkit run --resume`
// continues bit for bit as if it had never stopped.
//
// Layout (little-endian):
//   "SPHKCKPT"   8 bytes magic
//   u32 version (3), u32 dimension (2|3), u32 sizeof(Real), u32 0
//   u64 payload bytes, u64 FNV-1a 64-bit checksum of the payload
//   payload: the scene (resolved JSON, to check that a resume uses the same physics), the
//     solver's name and its state (Solver::saveState: e.g. WCSPH's resolved stiffness), the
//     clock (time, steps), the next particle id, the run's schedule (next frame, checkpoints
//     written) and counters (emitters, the density-error maxima), the series so far (version 3:
//     probe samples and solid-load rows, each as u64 rows, u64 values per row, f64 values; then
//     u64 solids and per solid the open interval's impulse, f64 force[3] and torque[3], then
//     f64 the interval's length), the particle count, and every state
//     field of the ParticleSet in forEachField order, each as (name, bytes per particle, data):
//     the built-in arrays and the ones the solver registered (warm-start values).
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

/// The version written: 3 adds the probe samples and solid loads so far to version 2. Versions
/// from kOldestCheckpointVersion on are read (a version 2 checkpoint resumes with empty series).
inline constexpr std::uint32_t kCheckpointVersion = 3;
inline constexpr std::uint32_t kOldestCheckpointVersion = 2;

/// The checkpoint of a run (with its schedule, sim.progress()).
std::string encodeCheckpoint(const SimulationBase& sim);

/// Writes a checkpoint atomically.
void writeCheckpoint(const std::filesystem::path& file, const SimulationBase& sim);

/// Restores a checkpoint into `sim`, freshly built from the same scene (its schedule included:
/// sim.progress()). Throws CheckpointError.
void readCheckpoint(const std::filesystem::path& file, SimulationBase& sim);

}  // namespace sph
