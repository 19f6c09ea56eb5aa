// The minimap keeps a picture of the scene and draws it again only when the scene changed; these
// check that the picture shows the nodes where they are, follows a move, and that a graph of
// thousands of nodes shows their boxes.
#include <QTest>

#include "app/canvas/minimap.h"
#include "app/canvas/node_item.h"
#include "nodes/register_all.h"
#include "tests/support/canvas_fixture.h"

using namespace skygraph;
using namespace skygraph::app;

class MinimapTest : public test::CanvasFixture {
  Q_OBJECT

  // What the map shows at the middle of node `id`, against its empty background.
  bool mapShowsNodeAt(const QString& id) {
    Minimap* map = view_->minimap();
    const QImage img = map->grab().toImage();
    const QPoint at = map->toMap(scene_->nodeRect(id)).center().toPoint();
    const QColor c = img.pixelColor(at);
    const QColor background = img.pixelColor(QPoint(map->width() / 2, 3));  // the frame's inside
    return c != background && c.lightness() < 240;
  }
  void showMap() {
    view_->resetZoom();
    view_->centerOn(0, 0);
    QTRY_VERIFY(view_->minimap()->isVisible());
    QCoreApplication::processEvents();
  }

 private slots:
  void initTestCase() { registerAllNodes(registry_); }
  void init() { QVERIFY(openCanvas()); }
  void cleanup() { closeCanvas(); }

  void theMapShowsTheNodesWhereTheyAreAndFollowsAMove() {
    addNode("walk", "ChainWalk", {0, 0});
    addNode("far", "ChainWalk", {3000, 2000});  // the two keep the map's scale as q moves
    addNode("q", "TabularQ", {3000, 0});
    showMap();
    for (const char* id : {"walk", "far", "q"}) QVERIFY2(mapShowsNodeAt(id), id);
    Minimap* map = view_->minimap();
    const QRectF old_place = scene_->nodeRect("q");
    const QPointF new_pos(1500, 1000);
    const QPoint new_spot =
        map->toMap(old_place.translated(new_pos - old_place.topLeft())).center().toPoint();
    const QPoint old_spot = map->toMap(old_place).center().toPoint();
    const QColor empty = map->grab().toImage().pixelColor(new_spot);
    undo_->push(new MoveNodesCommand(doc_.get(), {"q"}, {{3000, 0}}, {new_pos}));
    QCoreApplication::processEvents();
    QVERIFY(mapShowsNodeAt("q"));
    const QImage after = map->grab().toImage();
    QVERIFY(after.pixelColor(new_spot) != empty);
    QCOMPARE(after.pixelColor(old_spot), empty);  // and gone from where it was
  }

  void aGraphOfThousandsOfNodesShowsTheirBoxes() {
    std::vector<DocNode> nodes;
    for (int i = 0; i < 2500; ++i)
      nodes.push_back({QString("c%1").arg(i), "Counter", Json::object(),
                       QPointF((i % 50) * 260.0, (i / 50) * 160.0)});
    undo_->push(new AddItemsCommand(doc_.get(), nodes, {}, "add"));
    showMap();
    for (const char* id : {"c0", "c49", "c1250", "c2499"}) QVERIFY2(mapShowsNodeAt(id), id);
    // Between the rows of boxes the map is empty.
    Minimap* map = view_->minimap();
    const QImage img = map->grab().toImage();
    const QRectF gap = map->toMap(QRectF(QPointF(0, scene_->nodeRect("c0").bottom() + 2), QSizeF(1, 1)));
    QVERIFY(img.pixelColor(gap.center().toPoint()) != img.pixelColor(map->toMap(scene_->nodeRect("c0")).center().toPoint()));
  }
};

QTEST_MAIN(MinimapTest)
#include "minimap_test.moc"
