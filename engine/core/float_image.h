#pragma once
// A linear float RGBA image in host memory, rows top to bottom. Renders are read back into this;
// the CPU references produce it; the metrics and image writers consume it. Alpha is coverage:
// 1 where an object covers the pixel centre, 0 for background.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace sl {

struct ImageF {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<glm::vec4> pixels; // width × height, row-major, y down

  glm::vec4 &at(std::uint32_t x, std::uint32_t y) { return pixels[std::size_t(y) * width + x]; }
  const glm::vec4 &at(std::uint32_t x, std::uint32_t y) const {
    return pixels[std::size_t(y) * width + x];
  }
};

inline ImageF makeImage(std::uint32_t width, std::uint32_t height, glm::vec4 fill = glm::vec4(0)) {
  return ImageF{width, height, std::vector<glm::vec4>(std::size_t(width) * height, fill)};
}

} // namespace sl
