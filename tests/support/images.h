// Telling a rendered picture from a blank one.
#pragma once

#include <QImage>

namespace skygraph::test {

// Variance of the gray level over all pixels: 0 for a picture of one color.
inline double luminanceVariance(const QImage& image) {
  double sum = 0.0;
  double sq = 0.0;
  const double n = static_cast<double>(image.width()) * image.height();
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const double l = qGray(image.pixel(x, y));
      sum += l;
      sq += l * l;
    }
  }
  const double mean = sum / n;
  return sq / n - mean * mean;
}

}  // namespace skygraph::test
