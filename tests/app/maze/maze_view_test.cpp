#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>
#include <numbers>

#include "tests/support/images.h"
#include "app/maze/colormap.h"
#include "app/maze/cov_ellipse.h"
#include "app/maze/maze_snapshot.h"
#include "app/maze/maze_view.h"

using skygraph::app::MazeSnapshot;
using skygraph::app::MazeView;

namespace {

using skygraph::test::luminanceVariance;

int colorDistance(QColor a, QColor b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) + std::abs(a.blue() - b.blue());
}

QPoint canvasPoint(const QRectF& plane, double x, double y) {
  return QPoint(static_cast<int>(std::lround(plane.left() + (x + 1.0) / 2.0 * plane.width())),
                static_cast<int>(std::lround(plane.bottom() - (y + 1.0) / 2.0 * plane.height())));
}

// Layout 0 of /work/shared/data/maze2d.json, a 4x4 heat map rising left to right.
MazeSnapshot sampleSnapshot() {
  MazeSnapshot m;
  m.walls = {{-0.7, 1, -0.7, 0.25}, {-0.8, 0, -0.4, 0},   {-0.4, 0, -0.4, 0.5}, {-0.5, -0.5, -0.1, -0.15},
             {-0.1, -0.15, -0.1, 0.5}, {-0.1, 0.5, 0.1, 0.5}, {0.1, 0.5, 0.1, -1},  {0.4, 0.5, 0.4, -0.3},
             {0.4, -0.3, 0.6, 0.2}, {0.6, 0.2, 0.6, 1}};
  m.start = {-0.8, 0.1};
  m.goal = {0.75, 0.0};
  m.value_nx = 4;
  m.value_ny = 4;
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) m.values.push_back(ix / 3.0);
  }
  m.episode = 12;
  m.episode_return = 0.5;
  return m;
}

}  // namespace

class MazeViewTest : public QObject {
  Q_OBJECT

 private slots:
  void ellipseOfDiagonalCovariance() {
    const auto e = skygraph::app::covarianceEllipse({4.0, 0.0, 0.0, 1.0});
    QVERIFY(std::abs(e.major - 2.0) < 1e-12);
    QVERIFY(std::abs(e.minor - 1.0) < 1e-12);
    QVERIFY(std::abs(e.angle) < 1e-12);
    const auto tall = skygraph::app::covarianceEllipse({1.0, 0.0, 0.0, 9.0});
    QVERIFY(std::abs(tall.major - 3.0) < 1e-12);
    QVERIFY(std::abs(std::abs(tall.angle) - std::numbers::pi / 2) < 1e-12);
  }

  void ellipseOfCorrelatedCovariance() {
    // [[2, 1], [1, 2]] has eigenvalues 3 and 1, the larger along (1, 1).
    const auto e = skygraph::app::covarianceEllipse({2.0, 1.0, 1.0, 2.0});
    QVERIFY(std::abs(e.major - std::sqrt(3.0)) < 1e-12);
    QVERIFY(std::abs(e.minor - 1.0) < 1e-12);
    QVERIFY(std::abs(e.angle - std::numbers::pi / 4) < 1e-12);
  }

  void viridisEndpoints() {
    QVERIFY(colorDistance(skygraph::app::viridis(0.0), QColor(0x44, 0x01, 0x54)) <= 3);
    QVERIFY(colorDistance(skygraph::app::viridis(1.0), QColor(0xfd, 0xe7, 0x25)) <= 3);
    QVERIFY(colorDistance(skygraph::app::viridis(-5.0), skygraph::app::viridis(0.0)) == 0);
    QVERIFY(!skygraph::app::viridis(std::numeric_limits<double>::quiet_NaN()).isValid());
    QVERIFY(skygraph::app::viridis(0.8).lightness() > skygraph::app::viridis(0.2).lightness());
  }

  void pngExportIsNotBlank() {
    QTemporaryDir dir;
    MazeView view;
    view.setSnapshot(sampleSnapshot());
    const QString path = dir.filePath(QStringLiteral("maze.png"));
    QVERIFY(view.exportPng(path, 500));
    const QImage image(path);
    QCOMPARE(image.size(), QSize(500, 500));
    QVERIFY(luminanceVariance(image) > 0.0);
  }

  void pngShowsWallsAndHeatMap() {
    MazeView view;
    view.setShowWind(false);
    view.setSnapshot(sampleSnapshot());
    const int size = 600;
    const QImage image = view.toImage(size);
    const QRectF plane = view.planeRect(QSize(size, size));
    QVERIFY(plane.width() > size / 2 && std::abs(plane.width() - plane.height()) < 1e-9);

    // Wall midpoints are dark.
    for (const auto& w : sampleSnapshot().walls) {
      const QColor c = image.pixelColor(canvasPoint(plane, (w[0] + w[2]) / 2, (w[1] + w[3]) / 2));
      QVERIFY2(c.red() < 70 && c.green() < 70 && c.blue() < 70, qPrintable(c.name()));
    }
    // Cell centers away from walls carry the colormap: the lowest column, then the highest.
    const QColor low = image.pixelColor(canvasPoint(plane, -0.9, -0.6));
    const QColor high = image.pixelColor(canvasPoint(plane, 0.9, -0.6));
    QVERIFY2(colorDistance(low, skygraph::app::viridis(0.0)) < 30, qPrintable(low.name()));
    QVERIFY2(colorDistance(high, skygraph::app::viridis(1.0)) < 30, qPrintable(high.name()));

    view.setShowHeatMap(false);
    const QColor plain = view.toImage(size).pixelColor(canvasPoint(plane, 0.9, -0.6));
    QVERIFY(colorDistance(plain, view.palette().color(QPalette::Base)) < 10);
  }

  void everyLayerPaintsWithoutTrouble() {
    MazeSnapshot m = sampleSnapshot();
    m.values[3] = std::numeric_limits<double>::quiet_NaN();
    m.bfs.push_back({{0.0, 0.0}, {0.01, 0.004, 0.004, 0.02}});
    m.targets.push_back({0.2, 0.3});
    m.trajectory = {{-0.8, 0.1}, {-0.6, -0.2}, {0.2, -0.6}};
    m.arrows.push_back({0.0, 0.0, 0.03, 0.0});
    m.arrows.push_back({0.5, 0.5, 0.0, 0.0});
    MazeView view;
    view.setSnapshot(m);
    view.setValueRange(-1.0, 1.0);
    QVERIFY(luminanceVariance(view.toImage(300)) > 0.0);
    view.setSnapshot(MazeSnapshot{});
    QVERIFY(!view.toImage(64).isNull());
  }
};

QTEST_MAIN(MazeViewTest)
#include "maze_view_test.moc"
