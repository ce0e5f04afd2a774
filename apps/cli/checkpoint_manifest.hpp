#pragma once
// The checkpoints of an MPI run (docs/mpi.md, "Checkpoints"): one file per rank in the serial
// checkpoint format (sph::writeCheckpoint of the rank's owned particles), listed with the run's
// rank count, time and step in a JSON manifest, checkpoint_NNNNNN.json. The MPI build writes
// them (mpi_run.cpp) and both builds read them: the MPI build on any number of ranks, the
// serial build into one set. Nothing here needs MPI.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/scene/simulation.hpp"

namespace sphkit {

inline constexpr const char* kManifestFormat = "sphkit MPI checkpoint";
inline constexpr unsigned kManifestVersion = 1;

/// What a manifest says.
struct CheckpointManifest {
  unsigned long long ranks = 0, step = 0, particles = 0;
  double time = 0;
  std::vector<std::string> files;          ///< per rank: a file name in the manifest's folder
  std::vector<unsigned long long> counts;  ///< per rank: its particles
};

/// The file names of checkpoint `stem` (e.g. "checkpoint_000003"): the manifest stem.json and
/// rank r's particles stem.rankRRRR.sphc.
std::string manifestName(const std::string& stem);
std::string rankFileName(const std::string& stem, int rank);

/// The manifest of checkpoint `stem` of `sim` (at its time and step) over counts.size() ranks.
std::string manifestText(const sph::SimulationBase& sim, const std::string& stem,
                         const std::vector<unsigned long long>& counts);
/// Parses a manifest. Throws std::runtime_error "/json/path: what is wrong".
CheckpointManifest parseManifest(const std::string& text);

/// Reads files first, first + stride, ... of `m` (in `dir`) into `sim`, their particles one after
/// the other, and checks each against the manifest (step, time, count). With no file in that
/// sequence, reads the first for the run's state (clock, solver state, counters) and keeps no
/// particles. Throws sph::CheckpointError naming the file.
void readShare(sph::SimulationBase& sim, const std::filesystem::path& dir, const CheckpointManifest& m,
               std::size_t first, std::size_t stride);

/// The serial build's resume of an MPI checkpoint: every rank's file into one set, sorted by id
/// (the serial build's order with numerics.reorder_interval = 0), the total checked against the
/// manifest. Throws sph::CheckpointError.
void readManifestCheckpoint(const std::filesystem::path& manifest, sph::SimulationBase& sim);

}  // namespace sphkit
