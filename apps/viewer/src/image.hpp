#pragma once
// RGB8 images read back from the framebuffer, and writing them as PNG (libpng).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace sph::viewer {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel

  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// Reads the colour buffer of the bound read framebuffer (width x height from its origin),
/// flipped so that row 0 is the top of the picture.
Image readFramebuffer(int width, int height);

/// Writes an 8-bit RGB PNG atomically (temporary file, then rename); throws std::runtime_error.
void writePng(const std::filesystem::path& path, const Image& image);

/// Reads an 8-bit PNG back as RGB (for tests); throws std::runtime_error.
Image readPng(const std::filesystem::path& path);

}  // namespace sph::viewer
