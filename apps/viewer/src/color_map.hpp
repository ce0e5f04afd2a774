#pragma once
// Colour maps for particle fields: a value in [lo, hi] becomes an RGB colour.
#include <array>
#include <cstdint>

#include <glm/glm.hpp>

namespace sph::viewer {

enum class ColorMapKind { Viridis, Turbo, CoolWarm };

inline constexpr std::array<const char*, 3> kColorMapNames = {"viridis", "turbo", "coolwarm"};

/// Colour of t in [0, 1] (clamped) on the map.
glm::vec3 colorMap(ColorMapKind kind, float t);

/// Same, packed as RGBA8 (alpha 255) for the per-instance buffer.
std::uint32_t colorMapPacked(ColorMapKind kind, float t);

}  // namespace sph::viewer
