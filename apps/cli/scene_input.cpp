#include "scene_input.hpp"

#include <iostream>

#include "commands.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sphkit {

std::optional<sph::SceneDesc> loadScene(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    if (file.empty())
      return sph::parseScene(sph::defaultSceneText(), "built-in default scene (scenes/dam_break_2d.json)", overrides,
                             "dam_break_2d");
    return sph::loadSceneFile(file, overrides);
  } catch (const sph::SceneError& e) {
    error(e.what());
    return std::nullopt;
  }
}

}  // namespace sphkit
