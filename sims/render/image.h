#pragma once

#include <cstdint>
#include <vector>

namespace skygraph::render {

// An 8-bit RGBA picture, rows top to bottom, as PNG files and Qt images expect.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;
};

}  // namespace skygraph::render
