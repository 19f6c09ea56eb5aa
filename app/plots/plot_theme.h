// Shared look of the QCustomPlot-based plots: colors follow the widget palette so a plot sits
// well in a light or a dark theme, and series colors are a qualitative set that stays
// distinguishable on both.
#pragma once

#include <QColor>
#include <QPalette>

class QCustomPlot;

namespace skygraph::app {

// Tableau 10, cycled.
QColor seriesColor(int index);

// Backgrounds, axes, grid, legend and title from the palette. Call again on palette change.
void applyPlotTheme(QCustomPlot* plot, const QPalette& palette);

}  // namespace skygraph::app
