#pragma once
// Atomic file writes: the data goes to a temporary file beside the target, is flushed to disk,
// and is then renamed over the target, so a reader (or a crash) never sees a torn file.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sph {

/// Thrown when a file cannot be written or read; the message names the file and the reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `data` to `path` atomically (temp file in the same folder, fsync, rename).
void writeFileAtomic(const std::filesystem::path& path, std::string_view data);

/// Reads a whole file; throws IoError naming the file.
std::string readFile(const std::filesystem::path& path);

/// Why `dir` cannot be an output folder because of what the path names, or "" when it can: the
/// path, or a folder it would be made in, is an existing file ("output folder a/b: a is a file,
/// not a folder"). Bad input (exit 2 on the command line), found before anything runs; a folder
/// that cannot be made for other reasons (permissions, a full disk) is left to the write.
std::string outputFolderProblem(const std::filesystem::path& dir);

}  // namespace sph
