#include "app/maze/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace skygraph::app {

namespace {

// Viridis sampled at 19 evenly spaced points; linear interpolation between them is within a
// few levels of the full 256-entry table.
constexpr std::array<std::array<double, 3>, 19> kViridis = {{
    {0.26667, 0.00392, 0.32941}, {0.28235, 0.08627, 0.40784}, {0.28235, 0.15686, 0.47059},
    {0.26667, 0.22353, 0.51373}, {0.24314, 0.29020, 0.53725}, {0.21569, 0.35294, 0.54902},
    {0.19216, 0.40784, 0.55686}, {0.16863, 0.45882, 0.55686}, {0.14902, 0.50980, 0.55686},
    {0.12941, 0.56863, 0.54902}, {0.12157, 0.61961, 0.53725}, {0.14510, 0.67059, 0.50980},
    {0.20784, 0.71765, 0.47451}, {0.30588, 0.76471, 0.41961}, {0.42353, 0.80392, 0.35294},
    {0.55686, 0.83922, 0.27059}, {0.70980, 0.87059, 0.16863}, {0.85490, 0.89020, 0.09804},
    {0.99216, 0.90588, 0.14510},
}};

}  // namespace

QColor viridis(double t) {
  if (std::isnan(t)) return {};
  const double pos = std::clamp(t, 0.0, 1.0) * static_cast<double>(kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(pos), kViridis.size() - 2);
  const double f = pos - static_cast<double>(i);
  const auto& a = kViridis[i];
  const auto& b = kViridis[i + 1];
  return QColor::fromRgbF(static_cast<float>(a[0] + (b[0] - a[0]) * f),
                          static_cast<float>(a[1] + (b[1] - a[1]) * f),
                          static_cast<float>(a[2] + (b[2] - a[2]) * f));
}

}  // namespace skygraph::app
