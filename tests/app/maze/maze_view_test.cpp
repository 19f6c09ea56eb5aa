#include <QDir>
#include <QImage>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "tests/support/images.h"
#include "app/maze/colormap.h"
#include "app/maze/cov_ellipse.h"
#include "app/maze/maze_snapshot.h"
#include "app/maze/maze_view.h"

using skygraph::app::MazeSnapshot;
using skygraph::app::MazeView;
using Layer = skygraph::app::MazeView::Layer;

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
  m.valid = true;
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

// A snapshot with every layer, roughly what a learner has after some episodes: V rises toward
// the goal, arrows point at it, a wind swirls around the center.
MazeSnapshot richSnapshot() {
  MazeSnapshot m = sampleSnapshot();
  const int n = 24;
  m.value_nx = m.value_ny = n;
  m.values.clear();
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = -1 + (ix + 0.5) * 2.0 / n;
      const double y = -1 + (iy + 0.5) * 2.0 / n;
      m.values.push_back(-3.0 * std::hypot(x - m.goal[0], y - m.goal[1]) + 0.4 * std::sin(3 * y));
      m.greedy_action.push_back((ix + iy) % 8);
      m.greedy_q.push_back(m.values.back() - 0.01);
    }
  }
  m.action_labels = {"N", "NE", "E", "SE", "S", "SW", "W", "NW"};
  m.wind_n = 11;
  for (int j = 0; j < 11; ++j) {
    for (int i = 0; i < 11; ++i) {
      const double x = -1 + (i + 0.5) * 2.0 / 11;
      const double y = -1 + (j + 0.5) * 2.0 / 11;
      const double r = std::hypot(x, y);
      const double s = r < 0.5 ? 0.125 : (r < 1.0 ? 1.0 : 0.0);
      m.wind.push_back({r > 0 ? -y / r * s : 0.0, r > 0 ? x / r * s : 0.0});
    }
  }
  for (int k = 0; k < 5; ++k) {
    const double a = k * 1.2;
    m.bfs.push_back({{0.6 * std::cos(a), 0.6 * std::sin(a)}, {0.02, 0.006 * (k - 2), 0.006 * (k - 2), 0.012}});
    m.targets.push_back({0.6 * std::cos(a), 0.6 * std::sin(a)});
  }
  m.trajectory = {{-0.8, 0.1}, {-0.75, -0.2}, {-0.5, -0.6}, {-0.1, -0.75}, {0.25, -0.7}, {0.3, -0.4}};
  for (int iy = 0; iy < 10; ++iy) {
    for (int ix = 0; ix < 10; ++ix) {
      const double x = -1 + (ix + 0.5) * 0.2;
      const double y = -1 + (iy + 0.5) * 0.2;
      const double dx = m.goal[0] - x;
      const double dy = m.goal[1] - y;
      const double d = std::hypot(dx, dy);
      m.arrows.push_back({x, y, 0.07 * dx / d, 0.07 * dy / d});
    }
  }
  // A model that moves every BF 0.3 up for action 0 and 0.3 right for action 1.
  m.model_arrows.resize(2);
  for (const auto& b : m.bfs) {
    m.model_arrows[0].push_back({b.center[0], b.center[1], 0.0, 0.3});
    m.model_arrows[1].push_back({b.center[0], b.center[1], 0.3, 0.0});
  }
  return m;
}

// Nothing but a plane, start and goal out of the way, and V on a 4x4 grid.
MazeSnapshot bareSnapshot(double (*value)(int ix, int iy)) {
  MazeSnapshot m;
  m.valid = true;
  m.start = {-0.8, -0.8};
  m.goal = {0.8, -0.8};
  m.value_nx = m.value_ny = 4;
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) m.values.push_back(value(ix, iy));
  }
  m.arrows.push_back({0.5, 0.5, 0.1, 0.0});
  return m;
}

void showAt(MazeView& view, QSize size) {
  view.resize(size);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
}

// The widget as painted by its own paintEvent (readout included, unlike toImage()).
QImage grabbed(MazeView& view) { return view.grab().toImage().convertToFormat(QImage::Format_ARGB32); }

int countPixels(const QImage& image, const QRect& area, const std::function<bool(QColor)>& pick) {
  int n = 0;
  const QRect r = area.intersected(image.rect());
  for (int y = r.top(); y <= r.bottom(); ++y) {
    for (int x = r.left(); x <= r.right(); ++x) n += pick(image.pixelColor(x, y)) ? 1 : 0;
  }
  return n;
}

QRect boundsOf(const QImage& image, const std::function<bool(QColor)>& pick) {
  QRect box;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (pick(image.pixelColor(x, y))) box |= QRect(x, y, 1, 1);
    }
  }
  return box;
}

double readoutNumber(const QString& readout, const QString& key) {
  const QRegularExpression re(QRegularExpression::escape(key) + QStringLiteral(" ([\\x{2212}\\-]?[0-9.]+)"));
  const auto match = re.match(readout);
  if (!match.hasMatch()) return std::numeric_limits<double>::quiet_NaN();
  QString t = match.captured(1);
  t.replace(QChar(0x2212), QLatin1Char('-'));
  return t.toDouble();
}

QPalette darkPalette() {
  QPalette p;
  p.setColor(QPalette::Window, QColor(0x2b, 0x2b, 0x2e));
  p.setColor(QPalette::Base, QColor(0x1e, 0x1e, 0x21));
  p.setColor(QPalette::Text, QColor(0xe6, 0xe6, 0xe6));
  p.setColor(QPalette::WindowText, QColor(0xe6, 0xe6, 0xe6));
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(0x70, 0x70, 0x74));
  p.setColor(QPalette::Highlight, QColor(0x3d, 0x8e, 0xe6));
  p.setColor(QPalette::HighlightedText, Qt::white);
  return p;
}

const QColor kStartColor(0x59, 0xa1, 0x4f);
const QColor kGoalColor(0xe1, 0x57, 0x59);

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
    // The file shows the maze, not only some picture: dark walls and the heat map's ends.
    const QRectF plane = view.planeRect(QSize(500, 500));
    for (const auto& w : sampleSnapshot().walls) {
      const QColor c = image.pixelColor(canvasPoint(plane, (w[0] + w[2]) / 2, (w[1] + w[3]) / 2));
      QVERIFY2(c.red() < 70 && c.green() < 70 && c.blue() < 70, qPrintable(c.name()));
    }
    QVERIFY(colorDistance(image.pixelColor(canvasPoint(plane, -0.9, -0.6)), skygraph::app::viridis(0.0)) < 30);
    QVERIFY(colorDistance(image.pixelColor(canvasPoint(plane, 0.9, -0.6)), skygraph::app::viridis(1.0)) < 30);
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

  void noMazeShowsPlaceholderOnly() {
    MazeView view;
    showAt(view, QSize(500, 500));
    const QImage empty = grabbed(view);
    const QColor window = view.palette().color(QPalette::Window);
    const auto near = [](QColor target) { return [target](QColor c) { return colorDistance(c, target) < 40; }; };
    // No S, no G, no frame: only the placeholder text, centred.
    QCOMPARE(countPixels(empty, empty.rect(), near(kStartColor)), 0);
    QCOMPARE(countPixels(empty, empty.rect(), near(kGoalColor)), 0);
    const auto ink = [window](QColor c) { return colorDistance(c, window) > 120; };
    QVERIFY(countPixels(empty, empty.rect(), ink) > 60);
    const QRect text = boundsOf(empty, ink);
    QVERIFY2(std::abs(text.center().x() - 250) < 25 && std::abs(text.center().y() - 250) < 25,
             qPrintable(QStringLiteral("%1,%2").arg(text.center().x()).arg(text.center().y())));
    QVERIFY(text.height() < 100);
    QVERIFY(view.legendRect(Layer::HeatMap, view.size()).isEmpty());

    view.setPlaceholder(QStringLiteral("Run or reset the graph to see its maze."));
    QCOMPARE(view.placeholder(), QStringLiteral("Run or reset the graph to see its maze."));
    const QImage other = grabbed(view);
    QVERIFY(other != empty);

    MazeSnapshot m = sampleSnapshot();
    view.setSnapshot(m);
    const QImage maze = grabbed(view);
    QVERIFY(countPixels(maze, maze.rect(), near(kStartColor)) > 10);
    // The same layout with valid unset is still "no maze".
    m.valid = false;
    view.setSnapshot(m);
    QCOMPARE(grabbed(view), other);

    view.setSnapshot(sampleSnapshot());
    view.clear();
    QVERIFY(!view.snapshot().valid);
    QCOMPARE(grabbed(view), other);
    QVERIFY(view.captionText().isEmpty());
  }

  void flatValuesDrawNeitherArrowsNorHeatMap() {
    MazeView view;
    showAt(view, QSize(600, 600));
    const QColor base = view.palette().color(QPalette::Base);
    const QColor text = view.palette().color(QPalette::Text);
    const auto arrowInk = [text](QColor c) { return colorDistance(c, text) < 150; };

    for (const bool none : {false, true}) {
      MazeSnapshot flat = bareSnapshot([](int, int) { return 0.0; });
      if (none) {
        flat.values.clear();
        flat.value_nx = flat.value_ny = 0;
      }
      view.setSnapshot(flat);
      QVERIFY(!view.learned());
      QVERIFY(!view.layerAvailable(Layer::HeatMap));
      QVERIFY(!view.layerAvailable(Layer::Arrows));
      QVERIFY2(view.captionText().contains(QStringLiteral("not learned yet")), qPrintable(view.captionText()));
      const QImage image = grabbed(view);
      const QRectF plane = view.planeRect(view.size());
      QVERIFY(colorDistance(image.pixelColor(canvasPoint(plane, -0.9, 0.6)), base) < 10);
      QVERIFY(colorDistance(image.pixelColor(canvasPoint(plane, 0.9, 0.6)), base) < 10);
      const QRect arrowBox = QRect(canvasPoint(plane, 0.4, 0.6), canvasPoint(plane, 0.6, 0.4));
      QCOMPARE(countPixels(image, arrowBox, arrowInk), 0);
    }

    view.setSnapshot(bareSnapshot([](int ix, int) { return ix / 3.0; }));
    QVERIFY(view.learned());
    QVERIFY(!view.captionText().contains(QStringLiteral("not learned yet")));
    const QImage image = grabbed(view);
    const QRectF plane = view.planeRect(view.size());
    QVERIFY2(colorDistance(image.pixelColor(canvasPoint(plane, 0.9, -0.3)), skygraph::app::viridis(1.0)) < 30,
             qPrintable(image.pixelColor(canvasPoint(plane, 0.9, -0.3)).name()));
    // On the heat map the arrows are white.
    const QRect arrowBox = QRect(canvasPoint(plane, 0.4, 0.6), canvasPoint(plane, 0.6, 0.4));
    QVERIFY(countPixels(image, arrowBox, [](QColor c) { return c.lightness() > 200; }) > 5);
  }

  void legendEntriesToggleTheirLayers() {
    MazeView view;
    showAt(view, QSize(620, 640));
    view.setSnapshot(richSnapshot());
    QSignalSpy spy(&view, &MazeView::togglesChanged);
    const QRectF plane = view.planeRect(view.size());
    const QRectF widget(QPointF(0, 0), QSizeF(view.size()));
    const Layer all[] = {Layer::Arrows, Layer::Wind,    Layer::Bfs,  Layer::Targets,
                         Layer::Path,   Layer::HeatMap, Layer::Model};
    std::vector<QRectF> seen;
    for (const Layer layer : all) {
      const QRectF r = view.legendRect(layer, view.size());
      QVERIFY(!r.isEmpty());
      QVERIFY2(!r.intersects(plane), "the legend covers the plane");
      QVERIFY(widget.contains(r));
      for (const QRectF& other : seen) QVERIFY(!r.intersects(other));
      seen.push_back(r);
      QVERIFY(view.layerAvailable(layer));
    }
    int clicks = 0;
    for (const Layer layer : all) {
      const bool before = view.layerShown(layer);
      QTest::mouseClick(&view, Qt::LeftButton, {}, view.legendRect(layer, view.size()).center().toPoint());
      QCOMPARE(view.layerShown(layer), !before);
      QCOMPARE(spy.count(), ++clicks);
      QTest::mouseClick(&view, Qt::LeftButton, {}, view.legendRect(layer, view.size()).center().toPoint());
      QCOMPARE(view.layerShown(layer), before);
      QCOMPARE(spy.count(), ++clicks);
    }

    // Seen in the picture: a click on "V(x) heat map" takes the colors off the plane.
    const QPoint cell = canvasPoint(plane, 0.8, 0.8);
    QVERIFY(colorDistance(grabbed(view).pixelColor(cell), view.palette().color(QPalette::Base)) > 40);
    QTest::mouseClick(&view, Qt::LeftButton, {}, view.legendRect(Layer::HeatMap, view.size()).center().toPoint());
    QVERIFY(!view.showHeatMap());
    const QRectF planeAfter = view.planeRect(view.size());
    QCOMPARE(planeAfter, plane);  // nothing jumps away from under the cursor
    QVERIFY(colorDistance(grabbed(view).pixelColor(canvasPoint(planeAfter, 0.8, 0.8)),
                          view.palette().color(QPalette::Base)) < 10);
    view.setShowHeatMap(true);

    // Layers the snapshot lacks keep their place, greyed.
    MazeSnapshot m = sampleSnapshot();
    view.setSnapshot(m);
    QVERIFY(!view.layerAvailable(Layer::Bfs));
    QVERIFY(!view.layerAvailable(Layer::Targets));
    QVERIFY(!view.layerAvailable(Layer::Wind));
    QVERIFY(view.layerAvailable(Layer::HeatMap));
    QVERIFY(!view.legendRect(Layer::Bfs, view.size()).isEmpty());

    // A wide view puts the legend beside the plane, still clear of it.
    view.setSnapshot(richSnapshot());
    view.resize(1100, 460);
    const QRectF widePlane = view.planeRect(view.size());
    for (const Layer layer : all) {
      const QRectF r = view.legendRect(layer, view.size());
      QVERIFY(!r.intersects(widePlane));
      QVERIFY(r.left() > widePlane.right());
      QVERIFY(QRectF(QPointF(0, 0), QSizeF(view.size())).contains(r));
    }
    QVERIFY(widePlane.height() > 300);
  }

  void hoverReadsTheCellUnderTheCursor() {
    MazeView view;
    showAt(view, QSize(600, 640));
    MazeSnapshot m = sampleSnapshot();
    m.greedy_action = std::vector<int>(16, 2);
    m.greedy_action[3] = 5;  // bottom row, rightmost cell
    m.greedy_q = std::vector<double>(16, 0.25);
    m.greedy_q[3] = 0.875;
    m.action_labels = {"N", "E", "S", "W", "", "NE"};
    view.setSnapshot(m);
    QRectF plane = view.planeRect(view.size());
    const QRect readout = view.readoutRect(view.size()).toRect();
    QVERIFY(!readout.intersects(plane.toRect()));
    const QImage idle = grabbed(view).copy(readout);

    QTest::mouseMove(&view, canvasPoint(plane, 0.9, -0.9));
    const QString r = view.readoutText();
    QVERIFY2(r.contains(QStringLiteral("greedy NE, Q 0.875")), qPrintable(r));
    QVERIFY2(std::abs(readoutNumber(r, QStringLiteral("V(x)")) - 1.0) < 0.01, qPrintable(r));
    QVERIFY(std::abs(readoutNumber(r, QStringLiteral("x")) - 0.9) < 0.01);
    QVERIFY(std::abs(readoutNumber(r, QStringLiteral("y")) + 0.9) < 0.01);
    QCOMPARE(view.toolTip(), r);
    QVERIFY(grabbed(view).copy(readout) != idle);

    // Between two cell centers V blends; the action is the nearest cell's, unnamed here.
    QTest::mouseMove(&view, canvasPoint(plane, 0.0, 0.1));
    const QString mid = view.readoutText();
    QVERIFY2(std::abs(readoutNumber(mid, QStringLiteral("V(x)")) - 0.5) < 0.01, qPrintable(mid));
    QVERIFY2(mid.contains(QStringLiteral("greedy S, Q 0.25")), qPrintable(mid));
    QTest::mouseMove(&view, canvasPoint(plane, -0.9, 0.9));
    QVERIFY(std::abs(readoutNumber(view.readoutText(), QStringLiteral("V(x)"))) < 0.01);

    // A new snapshot under a still cursor updates the readout.
    m.values.assign(16, 0.0);
    for (int i = 0; i < 16; ++i) m.values[static_cast<size_t>(i)] = (i % 4 == 0) ? 2.0 : 0.0;
    view.setSnapshot(m);
    QVERIFY2(std::abs(readoutNumber(view.readoutText(), QStringLiteral("V(x)")) - 2.0) < 0.01,
             qPrintable(view.readoutText()));

    // Off the plane, on its ticks or in the legend: no readout.
    QTest::mouseMove(&view, (plane.bottomLeft() + QPointF(-6, 6)).toPoint());
    QVERIFY(view.readoutText().isEmpty());
    QVERIFY(view.toolTip().isEmpty());
    QCOMPARE(grabbed(view).copy(readout), idle);
    QTest::mouseMove(&view, view.legendRect(Layer::Path, view.size()).center().toPoint());
    QVERIFY(view.readoutText().isEmpty());
    QVERIFY(view.toolTip().contains(QStringLiteral("Path")));

    // Before learning there is no greedy action to speak of.
    view.setSnapshot(bareSnapshot([](int, int) { return 0.0; }));
    plane = view.planeRect(view.size());
    QTest::mouseMove(&view, canvasPoint(plane, 0.2, 0.2));
    QVERIFY2(view.readoutText().contains(QStringLiteral("not learned yet")), qPrintable(view.readoutText()));
    QVERIFY(!view.readoutText().contains(QStringLiteral("greedy")));
  }

  void colorScaleGrowsWithinARun() {
    MazeView view;
    view.setShowWind(false);
    const int size = 600;
    const auto colorAt = [&](double x, double y) {
      const QImage image = view.toImage(size);
      return image.pixelColor(canvasPoint(view.planeRect(QSize(size, size)), x, y));
    };
    const auto rising = [](double lo, double hi) {
      MazeSnapshot m = sampleSnapshot();
      for (int iy = 0; iy < 4; ++iy) {
        for (int ix = 0; ix < 4; ++ix) m.values[static_cast<size_t>(iy * 4 + ix)] = lo + (hi - lo) * ix / 3.0;
      }
      return m;
    };
    QCOMPARE(view.valueScale(), MazeView::ValueScale::Growing);
    view.setSnapshot(rising(0.0, 1.0));
    view.setSnapshot(rising(0.0, 0.5));
    // The rightmost column, 0.5 now, keeps the color 0.5 had on the run's range [0, 1].
    QVERIFY2(colorDistance(colorAt(0.9, -0.6), skygraph::app::viridis(0.5)) < 30, qPrintable(colorAt(0.9, -0.6).name()));
    QCOMPARE(view.displayedValueRange(), std::make_pair(0.0, 1.0));
    view.setSnapshot(rising(-1.0, 0.5));
    QCOMPARE(view.displayedValueRange(), std::make_pair(-1.0, 1.0));
    // A flat snapshot neither draws nor widens the range.
    MazeSnapshot flat = rising(0.0, 0.0);
    flat.values.assign(16, 7.0);
    view.setSnapshot(flat);
    QCOMPARE(view.displayedValueRange(), std::make_pair(-1.0, 1.0));

    view.resetValueRange();
    view.setSnapshot(rising(0.0, 0.5));
    QCOMPARE(view.displayedValueRange(), std::make_pair(0.0, 0.5));
    QVERIFY(colorDistance(colorAt(0.9, -0.6), skygraph::app::viridis(1.0)) < 30);

    view.setValueRange(0.0, 2.0);
    QCOMPARE(view.valueScale(), MazeView::ValueScale::Fixed);
    view.setSnapshot(rising(0.0, 1.0));
    QVERIFY(colorDistance(colorAt(0.9, -0.6), skygraph::app::viridis(0.5)) < 30);
    view.resetValueRange();  // a chosen range survives a new run
    QCOMPARE(view.displayedValueRange(), std::make_pair(0.0, 2.0));

    view.setValueScale(MazeView::ValueScale::PerSnapshot);
    view.setSnapshot(rising(0.0, 0.5));
    QVERIFY(colorDistance(colorAt(0.9, -0.6), skygraph::app::viridis(1.0)) < 30);

    view.clearValueRange();
    QCOMPARE(view.valueScale(), MazeView::ValueScale::Growing);
    QCOMPARE(view.displayedValueRange(), std::make_pair(0.0, 0.5));

    // The color bar spans the run's range: its ends carry the colormap's ends.
    view.setSnapshot(rising(0.0, 2.0));
    view.setSnapshot(rising(0.0, 0.5));
    const QImage image = view.toImage(size);
    const QRectF plane = view.planeRect(QSize(size, size));
    const double fontPx = std::max(static_cast<double>(QFontInfo(view.font()).pixelSize()), size / 46.0);
    const int barX = static_cast<int>(plane.right() + fontPx) + 4;
    QVERIFY(colorDistance(image.pixelColor(barX, static_cast<int>(plane.top()) + 3), skygraph::app::viridis(1.0)) < 40);
    QVERIFY(colorDistance(image.pixelColor(barX, static_cast<int>(plane.bottom()) - 3), skygraph::app::viridis(0.0)) < 40);
  }

  void fontScaleGrowsTextLegendAndArrowHeads() {
    MazeView view;
    const QSize canvas(700, 700);
    view.resize(canvas);
    MazeSnapshot m = bareSnapshot([](int ix, int) { return ix / 3.0; });
    m.arrows = {{0.0, 0.4, 0.1, 0.0}};
    view.setSnapshot(m);
    view.setShowHeatMap(false);
    const QColor text = view.palette().color(QPalette::Text);
    const auto inkIn = [&](const QImage& image) {
      const QRectF plane = view.planeRect(canvas);
      const QRect box(canvasPoint(plane, -0.35, 0.65), canvasPoint(plane, 0.35, 0.15));
      return countPixels(image, box, [text](QColor c) { return colorDistance(c, text) < 200; });
    };
    const QRectF entry = view.legendRect(Layer::Bfs, canvas);
    const int ink = inkIn(view.toImage(700));
    QCOMPARE(view.fontScale(), 1.0);

    view.setFontScale(1.5);
    QCOMPARE(view.fontScale(), 1.5);
    const QRectF big = view.legendRect(Layer::Bfs, canvas);
    QVERIFY2(std::abs(big.height() / entry.height() - 1.5) < 0.1, qPrintable(QString::number(big.height() / entry.height())));
    QVERIFY(big.width() > entry.width() * 1.35);
    const QRectF plane = view.planeRect(canvas);
    const Layer all[] = {Layer::Arrows, Layer::Wind,    Layer::Bfs,  Layer::Targets,
                         Layer::Path,   Layer::HeatMap, Layer::Model};
    for (const Layer layer : all) {
      const QRectF r = view.legendRect(layer, canvas);
      QVERIFY(!r.intersects(plane));
      QVERIFY(QRectF(QPointF(0, 0), QSizeF(canvas)).contains(r));
    }
    const int bigInk = inkIn(view.toImage(700));
    QVERIFY2(bigInk > ink * 1.3, qPrintable(QStringLiteral("%1 vs %2").arg(bigInk).arg(ink)));

    // The placeholder grows too.
    view.clear();
    view.setFontScale(1.0);
    const QColor window = view.palette().color(QPalette::Window);
    const auto inkPx = [window](QColor c) { return colorDistance(c, window) > 120; };
    const QRect small = boundsOf(view.toImage(600), inkPx);
    view.setFontScale(1.5);
    const QRect large = boundsOf(view.toImage(600), inkPx);
    QVERIFY(large.height() > small.height() * 1.3);
  }

  void aSmallDockWithLargeTypeKeepsTheMazeLarge() {
    // The Maze dock at 1280x720 in presentation mode: about 540x340 px, fonts 1.5x. The names
    // of the layers beside the maze left it 110 px wide; the legend drops to boxes and glyphs.
    MazeView view;
    const QSize canvas(540, 340);
    view.resize(canvas);
    view.setSnapshot(bareSnapshot([](int ix, int) { return ix / 3.0; }));
    view.setFontScale(1.5);
    const QRectF plane = view.planeRect(canvas);
    QVERIFY2(plane.width() > 0.33 * canvas.width(), qPrintable(QString::number(plane.width())));
    const QRectF entry = view.legendRect(Layer::Bfs, canvas);
    QVERIFY(!entry.isEmpty() && !entry.intersects(plane));
    QVERIFY(QRectF(QPointF(0, 0), QSizeF(canvas)).contains(entry));
    // No label is drawn, so the name is in the tooltip, and a click still toggles the layer.
    QMouseEvent move(QEvent::MouseMove, entry.center(), view.mapToGlobal(entry.center()),
                     Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
    QVERIFY2(view.toolTip().contains("BFs"), qPrintable(view.toolTip()));
    const bool shown = view.layerShown(Layer::Bfs);
    QTest::mouseClick(&view, Qt::LeftButton, {}, entry.center().toPoint());
    QCOMPARE(view.layerShown(Layer::Bfs), !shown);
    // A dock with room keeps the names: the entry is wider than boxes and glyph alone.
    const QSize wide(1100, 500);
    view.resize(wide);
    QVERIFY(view.legendRect(Layer::Bfs, wide).width() > entry.width() * 1.5);
  }

  // Not a check: with MAZE_SHOTS set to a directory, pictures of the view to look at.
  void shots() {
    const QString dir = qEnvironmentVariable("MAZE_SHOTS");
    if (dir.isEmpty()) QSKIP("MAZE_SHOTS not set");
    QDir().mkpath(dir);
    for (const bool dark : {false, true}) {
      const QString tag = dark ? QStringLiteral("dark") : QStringLiteral("light");
      MazeView view;
      if (dark) view.setPalette(darkPalette());
      showAt(view, QSize(560, 620));
      view.setPlaceholder(QStringLiteral("This graph has no maze to show."));
      grabbed(view).save(dir + QStringLiteral("/placeholder_%1.png").arg(tag));
      MazeSnapshot flat = richSnapshot();
      flat.values.assign(flat.values.size(), 0.0);
      flat.greedy_q.assign(flat.greedy_q.size(), 0.0);
      view.setSnapshot(flat);
      grabbed(view).save(dir + QStringLiteral("/not_learned_%1.png").arg(tag));
      view.setSnapshot(richSnapshot());
      grabbed(view).save(dir + QStringLiteral("/heat_%1.png").arg(tag));
      QTest::mouseMove(&view, canvasPoint(view.planeRect(view.size()), 0.3, 0.55));
      grabbed(view).save(dir + QStringLiteral("/hover_%1.png").arg(tag));
      view.setShowHeatMap(false);
      view.setShowBfs(false);
      grabbed(view).save(dir + QStringLiteral("/no_heat_%1.png").arg(tag));
      view.setShowHeatMap(true);
      view.setShowBfs(true);
      view.setFontScale(1.5);
      QTest::mouseMove(&view, canvasPoint(view.planeRect(view.size()), -0.3, 0.55));
      grabbed(view).save(dir + QStringLiteral("/scale15_%1.png").arg(tag));
      view.resize(1000, 560);
      QTest::mouseMove(&view, canvasPoint(view.planeRect(view.size()), -0.3, 0.55));
      grabbed(view).save(dir + QStringLiteral("/wide_scale15_%1.png").arg(tag));
      view.setFontScale(1.0);
      view.exportPng(dir + QStringLiteral("/export_%1.png").arg(tag), 900);
    }
  }
};

QTEST_MAIN(MazeViewTest)
#include "maze_view_test.moc"
