// The 5x7 caption font, checked against its glyphs drawn by hand: "1-" at scale 2 from (3, 1).
// '1' is rows "  #  ", " ##  ", "  #  " x 4, " ### " (10 pixels); '-' is "#####" on row 3 (5).
// Each font pixel is 2 x 2, the second glyph starts kGlyphAdvance * 2 = 12 pixels on.
#include "sims/render/bitmap_font.h"

#include <gtest/gtest.h>

namespace skygraph::render {
namespace {

Image blank(int w, int h) {
  return {w, h, std::vector<uint8_t>(static_cast<size_t>(w * h * 4), 0)};
}

bool set(const Image& im, int x, int y) {
  return im.rgba[(static_cast<size_t>(y) * im.width + x) * 4 + 3] == 255;
}

int setCount(const Image& im) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += set(im, x, y);
  return n;
}

TEST(BitmapFont, DrawsTheGlyphsPixelByPixelAtTheirAdvance) {
  Image im = blank(40, 20);
  drawText(im, 3, 1, "1-", 2, {10, 20, 30});
  EXPECT_EQ(setCount(im), 4 * (10 + 5));
  // '1': the top pixel at column 2, the foot " ### " on row 6.
  EXPECT_TRUE(set(im, 3 + 4, 1) && set(im, 3 + 5, 2));
  EXPECT_FALSE(set(im, 3 + 3, 1) || set(im, 3 + 6, 1));
  for (int x = 3 + 2; x < 3 + 8; ++x) EXPECT_TRUE(set(im, x, 1 + 12) && set(im, x, 1 + 13)) << x;
  // '-': ten pixels wide on rows 6-7 (font row 3), from x = 3 + 12.
  for (int x = 15; x < 25; ++x) EXPECT_TRUE(set(im, x, 7) && set(im, x, 8)) << x;
  EXPECT_FALSE(set(im, 14, 7) || set(im, 25, 7) || set(im, 15, 6) || set(im, 15, 9));
  const size_t p = (static_cast<size_t>(7) * 40 + 15) * 4;
  EXPECT_EQ(im.rgba[p], 10);
  EXPECT_EQ(im.rgba[p + 1], 20);
  EXPECT_EQ(im.rgba[p + 2], 30);
  EXPECT_EQ(textWidth("1-", 2), 22);  // (2 * 6 - 1) * 2
  EXPECT_EQ(textWidth("", 3), 0);
}

TEST(BitmapFont, UpperCaseIsLowerCaseAndAMissingGlyphIsAHollowBox) {
  Image upper = blank(8, 8), lower = blank(8, 8);
  drawText(upper, 0, 0, "A", 1, {255, 255, 255});
  drawText(lower, 0, 0, "a", 1, {255, 255, 255});
  EXPECT_EQ(upper.rgba, lower.rgba);
  Image box = blank(8, 8);
  drawText(box, 0, 0, "@", 1, {255, 255, 255});
  EXPECT_EQ(setCount(box), 5 + 5 + 2 * 5);  // top and bottom rows, both sides between
  EXPECT_FALSE(set(box, 2, 3));
}

TEST(BitmapFont, TextIsClippedToTheImage) {
  Image im = blank(4, 4);
  drawText(im, -3, -3, "8", 1, {255, 255, 255});
  // Of '8', only font rows 3-6 and columns 3-4 fall inside, as pixels (col - 3, row - 3):
  // " ### " -> (0, 0), "#   #" -> (1, 1), "#   #" -> (1, 2), " ### " -> (0, 3).
  EXPECT_TRUE(set(im, 0, 0) && set(im, 1, 1) && set(im, 1, 2) && set(im, 0, 3));
  EXPECT_EQ(setCount(im), 4);
}

}  // namespace
}  // namespace skygraph::render
