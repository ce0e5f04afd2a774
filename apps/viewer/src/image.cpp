#include "image.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include <png.h>

#include "gl.hpp"

namespace sph::viewer {

Image readFramebuffer(int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(width) * height * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, raw.data());
  img.rgb.resize(raw.size());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(&raw[static_cast<std::size_t>(height - 1 - y) * row], row, &img.rgb[static_cast<std::size_t>(y) * row]);
  return img;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  png_image pi{};
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(image.width);
  pi.height = static_cast<png_uint_32>(image.height);
  pi.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&pi, tmp.c_str(), 0, image.rgb.data(), image.width * 3, nullptr)) {
    const std::string why = pi.message;
    std::remove(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot write PNG: " + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot write PNG: " + ec.message());
  }
}

Image readPng(const std::filesystem::path& path) {
  png_image pi{};
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str()))
    throw std::runtime_error(path.string() + ": cannot read PNG: " + std::string(pi.message));
  pi.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  img.rgb.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.rgb.data(), 0, nullptr)) {
    png_image_free(&pi);
    throw std::runtime_error(path.string() + ": cannot decode PNG: " + std::string(pi.message));
  }
  return img;
}

}  // namespace sph::viewer
