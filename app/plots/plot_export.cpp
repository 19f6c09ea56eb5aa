#include "app/plots/plot_export.h"

#include <qcustomplot.h>

#include <QBuffer>
#include <QSvgGenerator>

namespace skygraph::app {

QByteArray plotPng(QCustomPlot* plot, int width, int height, double scale) {
  const QImage image = plot->toPixmap(width, height, scale).toImage();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  if (image.isNull() || !buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG"))
    return {};
  return bytes;
}

QByteArray plotSvg(QCustomPlot* plot, int width, int height, const QString& title) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  if (!buffer.open(QIODevice::WriteOnly)) return {};
  QSvgGenerator generator;
  generator.setOutputDevice(&buffer);
  generator.setSize(QSize(width, height));
  generator.setViewBox(QRect(0, 0, width, height));
  generator.setTitle(title);
  QCPPainter painter;
  if (!painter.begin(&generator)) return {};
  painter.setMode(QCPPainter::pmVectorized);
  plot->toPainter(&painter, width, height);
  if (!painter.end()) return {};
  return bytes;
}

}  // namespace skygraph::app
