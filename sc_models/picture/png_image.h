// An 8-bit RGB image and its PNG encoding (libpng). The encoding holds no time or text chunks,
// so the same pixels give the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace raycross {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 at the top, 3 bytes per pixel

  RgbImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  void set(std::size_t pixel, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    rgb[pixel * 3] = r;
    rgb[pixel * 3 + 1] = g;
    rgb[pixel * 3 + 2] = b;
  }
};

// The PNG file's bytes; throws std::runtime_error if libpng fails.
std::string png_bytes(const RgbImage& image);

}  // namespace raycross
