#pragma once
// Reading the scene a subcommand works on: a file or the built-in default, with --set values.
#include <optional>
#include <string>
#include <vector>

#include "sph/scene/scene.hpp"

namespace sphkit {

/// Loads and validates; on failure prints every problem and returns nullopt (exit code 2).
std::optional<sph::SceneDesc> loadScene(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace sphkit
