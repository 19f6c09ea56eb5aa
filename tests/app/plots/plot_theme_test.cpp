// The plots' theme: Tableau 10 (its published colours) cycled in both directions, and a plot
// rendered in a dark palette and in a light one takes the palette's base as its background and
// its text colour for the axes, so a plot never sits as a white box in a dark window.
#include "app/plots/plot_theme.h"

#include <qcustomplot.h>

#include <QTest>

using namespace skygraph::app;

namespace {

int distance(const QColor& a, const QColor& b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
         std::abs(a.blue() - b.blue());
}

QPalette palette(const QColor& base, const QColor& text) {
  QPalette p;
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::Text, text);
  return p;
}

}  // namespace

class PlotThemeTest : public QObject {
  Q_OBJECT

 private slots:
  void seriesColorsAreTableau10Cycled() {
    QCOMPARE(seriesColor(0), QColor("#4e79a7"));
    QCOMPARE(seriesColor(1), QColor("#f28e2b"));
    QCOMPARE(seriesColor(9), QColor("#bab0ac"));
    QCOMPARE(seriesColor(10), seriesColor(0));
    QCOMPARE(seriesColor(-1), seriesColor(9));
    QSet<QRgb> distinct;
    for (int i = 0; i < 10; ++i) distinct.insert(seriesColor(i).rgb());
    QCOMPARE(distinct.size(), 10);
  }

  void theBackgroundAndTheAxesFollowThePalette() {
    for (const auto& [base, text] : {std::pair{QColor(30, 30, 34), QColor(230, 230, 230)},
                                     {QColor(255, 255, 255), QColor(20, 20, 20)}}) {
      QCustomPlot plot;
      plot.resize(300, 200);
      plot.xAxis->setRange(0, 1);
      plot.yAxis->setRange(0, 1);
      applyPlotTheme(&plot, palette(base, text));
      QCOMPARE(plot.xAxis->tickLabelColor().rgb(), text.rgb());
      QCOMPARE(plot.xAxis->tickLabelColor().alphaF(), 0.75f);
      const QImage image = plot.toPixmap(300, 200).toImage();
      // The middle of the axis rect, away from the grid lines at 0.2 steps: the base colour.
      const QPoint inside(plot.xAxis->coordToPixel(0.5) + 7, plot.yAxis->coordToPixel(0.5) + 7);
      QVERIFY2(distance(image.pixelColor(inside), base) < 6,
               qPrintable(image.pixelColor(inside).name()));
      // The left axis line: the text colour at 75 % over the base.
      const int x = plot.axisRect()->left();
      const QColor axis = image.pixelColor(x, plot.yAxis->coordToPixel(0.5) + 7);
      const QColor want((3 * text.red() + base.red()) / 4, (3 * text.green() + base.green()) / 4,
                        (3 * text.blue() + base.blue()) / 4);
      QVERIFY2(distance(axis, want) < 40, qPrintable(axis.name() + " vs " + want.name()));
    }
  }
};

QTEST_MAIN(PlotThemeTest)
#include "plot_theme_test.moc"
