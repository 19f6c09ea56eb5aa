#pragma once

#include <string>
#include <vector>

#include "sims/render/image.h"

namespace skygraph::render {

// Returns an error text, or an empty string once the file is written.
std::string writePng(const Image& image, const std::string& path);

// Lays equally sized frames out left to right, top to bottom, `columns` to a row, with a
// caption strip under each frame showing its label. labels may be empty (no text) or hold one
// label per frame. Throws std::invalid_argument for no frames, frames of different sizes, a
// label count that does not match, or columns < 1.
Image contactSheet(const std::vector<Image>& frames, const std::vector<std::string>& labels,
                   int columns);

}  // namespace skygraph::render
