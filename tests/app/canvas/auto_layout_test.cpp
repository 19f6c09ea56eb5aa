#include <QRandomGenerator>
#include <QRectF>
#include <QTest>

#include "app/canvas/auto_layout.h"

namespace skygraph::app {

class AutoLayoutTest : public QObject {
  Q_OBJECT

 private slots:
  void aChainGoesLeftToRight();
  void randomAcyclicGraphsHaveNoOverlapAndForwardDataLinks();
  void theSameGraphGivesTheSameLayout();
  void eventLinksDoNotDefineColumns();
  void anEventOnlyNodeGoesRightOfItsSignaller();
  void sweepsUncrossASwappedPair();
  void cyclesStillGetAPlaceForEveryNode();
  void nodesAreSpacedByTheirSizes();
};

namespace {

std::vector<QRectF> rects(const std::vector<QPointF>& at, const std::vector<QSizeF>& sizes) {
  std::vector<QRectF> out;
  for (size_t i = 0; i < at.size(); ++i) out.emplace_back(at[i], sizes[i]);
  return out;
}

bool overlapping(const std::vector<QRectF>& r) {
  for (size_t i = 0; i < r.size(); ++i)
    for (size_t j = i + 1; j < r.size(); ++j)
      if (r[i].intersects(r[j])) return true;
  return false;
}

struct Random {
  std::vector<QSizeF> sizes;
  std::vector<LayoutEdge> edges;
};

// Edges only from lower to higher index: acyclic by construction.
Random randomDag(quint32 seed, int n, int m) {
  QRandomGenerator rng(seed);
  Random g;
  for (int i = 0; i < n; ++i)
    g.sizes.emplace_back(150 + 10 * rng.bounded(8), 60 + 20 * rng.bounded(6));
  for (int k = 0; k < m; ++k) {
    const int a = int(rng.bounded(n - 1));
    const int b = a + 1 + int(rng.bounded(n - a - 1));
    LayoutEdge e;
    e.from = a;
    e.to = b;
    e.data = rng.bounded(4) != 0;
    e.from_y = 50;
    e.to_y = 50;
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace

void AutoLayoutTest::aChainGoesLeftToRight() {
  const std::vector<QSizeF> sizes(4, QSizeF(150, 80));
  // Listed backwards, so that document order alone would get it wrong.
  const std::vector<LayoutEdge> edges = {{3, 2}, {2, 1}, {1, 0}};
  const auto at = layeredLayout(sizes, edges);
  for (int i = 0; i < 3; ++i) QVERIFY(at[i + 1].x() + 150 < at[i].x());
  // A chain is a straight line.
  for (int i = 0; i < 3; ++i) QCOMPARE(at[i].y(), at[3].y());
}

void AutoLayoutTest::randomAcyclicGraphsHaveNoOverlapAndForwardDataLinks() {
  for (quint32 seed = 1; seed <= 40; ++seed) {
    const Random g = randomDag(seed, 4 + int(seed % 17), 3 + int(seed * 7 % 40));
    const auto at = layeredLayout(g.sizes, g.edges);
    const auto r = rects(at, g.sizes);
    QVERIFY2(!overlapping(r), qPrintable(QString("seed %1").arg(seed)));
    for (const LayoutEdge& e : g.edges)
      if (e.data) QVERIFY2(r[e.from].right() < r[e.to].left(), qPrintable(QString("seed %1").arg(seed)));
  }
}

void AutoLayoutTest::theSameGraphGivesTheSameLayout() {
  const Random g = randomDag(7, 25, 50);
  QCOMPARE(layeredLayout(g.sizes, g.edges), layeredLayout(g.sizes, g.edges));
}

void AutoLayoutTest::eventLinksDoNotDefineColumns() {
  // 0 is the episode loop: it signals 1, 2 and 3, which form a data chain 1 -> 2 -> 3. Were
  // events layering links, the loop would push the whole chain a column right of it.
  const std::vector<QSizeF> sizes(4, QSizeF(150, 80));
  std::vector<LayoutEdge> edges = {{1, 2}, {2, 3}};
  for (int i = 1; i <= 3; ++i) edges.push_back({0, i, false});
  // Nor does the learner's answer carry the loop to the far right: a driver stays first.
  edges.push_back({3, 0, false});
  const std::vector<int> layer = layoutLayers(4, edges);
  QCOMPARE(layer[0], 0);
  QCOMPARE(layer[1], 0);
  QCOMPARE(layer[2], 1);
  QCOMPARE(layer[3], 2);
  const auto at = layeredLayout(sizes, edges);
  QVERIFY(!overlapping(rects(at, sizes)));
  QCOMPARE(at[1].x(), 0.0);
}

void AutoLayoutTest::anEventOnlyNodeGoesRightOfItsSignaller() {
  // A counter of episode ends, linked by an event only, sits right of the maze that signals it.
  const std::vector<LayoutEdge> edges = {{0, 1}, {1, 2, false}};
  const std::vector<int> layer = layoutLayers(3, edges);
  QCOMPARE(layer[2], layer[1] + 1);
}

void AutoLayoutTest::sweepsUncrossASwappedPair() {
  // Two parallel chains a0 -> a1 and b0 -> b1, listed so that the second column starts swapped.
  const std::vector<QSizeF> sizes(4, QSizeF(150, 80));
  const std::vector<LayoutEdge> edges = {{0, 3}, {1, 2}};
  const auto at = layeredLayout(sizes, edges);
  const bool first_above = at[0].y() < at[1].y();
  const bool its_target_above = at[3].y() < at[2].y();
  QCOMPARE(first_above, its_target_above);
}

void AutoLayoutTest::cyclesStillGetAPlaceForEveryNode() {
  const std::vector<QSizeF> sizes(3, QSizeF(150, 80));
  const std::vector<LayoutEdge> edges = {{0, 1}, {1, 2}, {2, 0}, {1, 1}};
  const auto at = layeredLayout(sizes, edges);
  QCOMPARE(at.size(), size_t(3));
  QVERIFY(!overlapping(rects(at, sizes)));
  QVERIFY(at[0].x() < at[1].x() && at[1].x() < at[2].x());  // the back link is the one dropped
}

void AutoLayoutTest::nodesAreSpacedByTheirSizes() {
  // A wide node pushes the next column out by its width, a tall one the next row down.
  const std::vector<QSizeF> sizes = {{400, 300}, {150, 80}, {150, 80}};
  const std::vector<LayoutEdge> edges = {{0, 2}, {1, 2}};
  LayoutOptions o;
  const auto at = layeredLayout(sizes, edges, o);
  QCOMPARE(at[2].x(), 400 + o.column_gap);
  const QRectF a(at[0], sizes[0]), b(at[1], sizes[1]);
  QVERIFY(!a.intersects(b));
  QVERIFY(std::abs(a.bottom() - b.top()) >= o.row_gap - 1 ||
          std::abs(b.bottom() - a.top()) >= o.row_gap - 1);
}

}  // namespace skygraph::app

QTEST_GUILESS_MAIN(skygraph::app::AutoLayoutTest)
#include "auto_layout_test.moc"
