#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "sims/render/image.h"

namespace skygraph::render {

// A 5x7 pixel font for captions, since the workbench links no font library. It knows digits,
// lower-case letters (upper case draws as lower case) and . , : ; = + - _ / ( ) % and space;
// other characters draw as a hollow box so a missing glyph is visible, not silently dropped.
constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 7;
constexpr int kGlyphAdvance = kGlyphWidth + 1;

int textWidth(std::string_view text, int scale);

// Draws with the top-left corner of the first glyph at (x, y), clipped to the image.
void drawText(Image& image, int x, int y, std::string_view text, int scale,
              std::array<uint8_t, 3> color);

}  // namespace skygraph::render
