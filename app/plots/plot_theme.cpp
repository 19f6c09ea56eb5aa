#include "app/plots/plot_theme.h"

#include <qcustomplot.h>

#include <array>

namespace skygraph::app {

QColor seriesColor(int index) {
  static constexpr std::array<QRgb, 10> kTableau10 = {
      0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f,
      0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac};
  const auto n = static_cast<int>(kTableau10.size());
  return QColor(kTableau10[static_cast<std::size_t>(((index % n) + n) % n)]);
}

namespace {

void styleAxis(QCPAxis* axis, const QColor& ink, const QColor& grid) {
  const QPen axisPen(ink, 1);
  axis->setBasePen(axisPen);
  axis->setTickPen(axisPen);
  axis->setSubTickPen(axisPen);
  axis->setTickLabelColor(ink);
  axis->setLabelColor(ink);
  axis->setTickLengthIn(0);
  axis->setTickLengthOut(4);
  axis->setSubTickLengthIn(0);
  axis->setSubTickLengthOut(2);
  axis->grid()->setPen(QPen(grid, 1, Qt::SolidLine));
  axis->grid()->setSubGridVisible(false);
  axis->grid()->setZeroLinePen(QPen(grid, 1, Qt::SolidLine));
}

}  // namespace

void applyPlotTheme(QCustomPlot* plot, const QPalette& palette) {
  const QColor base = palette.color(QPalette::Base);
  QColor ink = palette.color(QPalette::Text);
  QColor grid = ink;
  grid.setAlphaF(0.12f);
  QColor softInk = ink;
  softInk.setAlphaF(0.75f);

  plot->setBackground(base);
  for (QCPAxisRect* rect : plot->axisRects()) {
    rect->setBackground(Qt::NoBrush);
    for (QCPAxis* axis : rect->axes()) styleAxis(axis, softInk, grid);
  }

  if (plot->legend) {
    QColor legendBg = base;
    legendBg.setAlphaF(0.85f);
    QColor border = ink;
    border.setAlphaF(0.2f);
    plot->legend->setBrush(legendBg);
    plot->legend->setBorderPen(QPen(border, 1));
    plot->legend->setTextColor(ink);
  }

  for (int i = 0; i < plot->plotLayout()->elementCount(); ++i) {
    if (auto* title = qobject_cast<QCPTextElement*>(plot->plotLayout()->elementAt(i))) {
      title->setTextColor(ink);
    }
  }
}

}  // namespace skygraph::app
