#include "sims/render/png.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "sims/render/bitmap_font.h"

namespace skygraph::render {

namespace {

std::string sizeText(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

bool consistent(const Image& image) {
  return image.width > 0 && image.height > 0 &&
         image.rgba.size() == static_cast<size_t>(image.width) * image.height * 4;
}

}  // namespace

std::string writePng(const Image& image, const std::string& path) {
  if (!consistent(image)) {
    return "writePng: image " + sizeText(image) + " has " + std::to_string(image.rgba.size()) +
           " bytes, not width*height*4";
  }
  // libpng's simplified API reports errors in the struct rather than by longjmp, which would
  // skip C++ destructors.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgba.data(), 0, nullptr)) {
    std::string error = "writePng: " + path + ": " + png.message;
    png_image_free(&png);
    return error;
  }
  return {};
}

Image contactSheet(const std::vector<Image>& frames, const std::vector<std::string>& labels,
                   int columns) {
  if (frames.empty()) throw std::invalid_argument("contactSheet: no frames");
  if (columns < 1) {
    throw std::invalid_argument("contactSheet: columns " + std::to_string(columns) +
                                " must be at least 1");
  }
  if (!labels.empty() && labels.size() != frames.size()) {
    throw std::invalid_argument("contactSheet: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(frames.size()) + " frames");
  }
  const int fw = frames[0].width, fh = frames[0].height;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!consistent(frames[i]) || frames[i].width != fw || frames[i].height != fh) {
      throw std::invalid_argument("contactSheet: frame " + std::to_string(i) + " is " +
                                  sizeText(frames[i]) + ", not " + sizeText(frames[0]));
    }
  }
  const int count = static_cast<int>(frames.size());
  const int cols = std::min(columns, count);
  const int rows = (count + cols - 1) / cols;
  // Two-pixel strokes from 320-pixel frames up keep captions legible when sheets are scaled
  // down for print.
  const int scale = std::clamp(fw / 160, 1, 3);
  const int pad = 3 * scale;
  const int caption = kGlyphHeight * scale + 2 * pad;
  const int gap = std::max(2, fw / 160);
  const int cell_w = fw + gap, cell_h = fh + caption + gap;

  Image sheet{cols * cell_w + gap, rows * cell_h + gap, {}};
  sheet.rgba.assign(static_cast<size_t>(sheet.width) * sheet.height * 4, 255);
  for (int i = 0; i < count; ++i) {
    const int x0 = gap + (i % cols) * cell_w, y0 = gap + (i / cols) * cell_h;
    for (int y = 0; y < fh; ++y) {
      std::memcpy(&sheet.rgba[(static_cast<size_t>(y0 + y) * sheet.width + x0) * 4],
                  &frames[i].rgba[static_cast<size_t>(y) * fw * 4], static_cast<size_t>(fw) * 4);
    }
    if (labels.empty()) continue;
    // Text wider than the frame is clipped at its right edge rather than bleeding into the
    // neighbour: draw into a strip image, then copy the strip in.
    Image strip{fw, caption, std::vector<uint8_t>(static_cast<size_t>(fw) * caption * 4, 255)};
    const int text_x = std::max(pad, (fw - textWidth(labels[i], scale)) / 2);
    drawText(strip, text_x, pad, labels[i], scale, {30, 32, 38});
    for (int y = 0; y < caption; ++y) {
      std::memcpy(&sheet.rgba[(static_cast<size_t>(y0 + fh + y) * sheet.width + x0) * 4],
                  &strip.rgba[static_cast<size_t>(y) * fw * 4], static_cast<size_t>(fw) * 4);
    }
  }
  return sheet;
}

}  // namespace skygraph::render
