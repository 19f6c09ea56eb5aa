// Viridis, matplotlib's perceptually uniform colormap: lightness rises monotonically, so a value
// map reads correctly in grayscale and for color-blind viewers, unlike a rainbow.
#pragma once

#include <QColor>

namespace skygraph::app {

// t in [0, 1], clamped; NaN gives an invalid QColor.
QColor viridis(double t);

}  // namespace skygraph::app
