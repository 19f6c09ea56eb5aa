// A QCustomPlot as the bytes of a PNG or an SVG file, for the app's Export menu and for
// skygraph-plot alike; the caller writes them (atomically, with its own error messages).
#pragma once

#include <QByteArray>
#include <QString>

class QCustomPlot;

namespace skygraph::app {

// `scale` multiplies the pixels (2: twice as sharp, with the same layout). Empty on failure.
QByteArray plotPng(QCustomPlot* plot, int width, int height, double scale = 1.0);
// Vector paths and text (QSvgGenerator); `title` goes into the file's <title>. Empty on failure.
QByteArray plotSvg(QCustomPlot* plot, int width, int height, const QString& title);

}  // namespace skygraph::app
