#include <QApplication>
#include <QClipboard>
#include <QFile>
#include <QLineEdit>
#include <QPointer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>
#include <memory>

#include "app/canvas/callout_item.h"
#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/link_item.h"
#include "app/canvas/minimap.h"
#include "app/canvas/node_item.h"
#include "app/canvas/palette.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"
#include "app/document/graph_document.h"
#include "nodes/register_all.h"
#include "tests/support/canvas_fixture.h"

namespace skygraph::app {

class CanvasTest : public test::CanvasFixture {
  Q_OBJECT

 private slots:
  void initTestCase();
  void init() { QVERIFY(openCanvas()); }
  void cleanup() { closeCanvas(); }

  void addingANodeCreatesItsItemAndUndoRemovesIt();
  void nodeShowsItsTypesPortsAndHelp();
  void draggingFromAnOutPortToAnInPortLinks();
  void draggingFromAnInPortToAnOutPortLinksTheSameWay();
  void droppingOnEmptyCanvasCancels();
  void aDragRingsThePortsThatWouldTakeTheLink();
  void aLinkOfDifferentTypesIsRefusedWithBothTypes();
  void aSignalIntoADataInPortIsRefused();
  void aSecondLinkIntoASingleInPortIsRefused();
  void movingNodesIsOneUndoStep();
  void rubberBandSelectsNodes();
  void deleteAndUndoRestoreNodesAndLinks();
  void deletingALinkKeepsItsNodes();
  void copyPasteGivesNewIdsAndKeepsInnerLinks();
  void duplicateOffsetsTheCopy();
  void problemBadgesShowAndClear();
  void renameMovesTheLinks();
  void resetRebuildsFromTheDocument();
  void unknownTypesAndPortsAreStillDrawn();
  void paletteFiltersAndRequests();
  void quickAddOnDoubleClickAddsAtThatPlace();
  void tabOpensQuickAddAndEscapeClosesIt();
  void middleButtonAndSpaceDragPan();
  void wheelZoomKeepsThePointUnderTheMouse();
  void fitAllShowsEverythingAndMinimapAppearsWhenNeeded();
  void renderToPng();

 private:
  static void doubleClick(QWidget* w, const QPoint& at);

};

void CanvasTest::initTestCase() {
  registerAllNodes(registry_);
}

// As a mouse sends it: QTest::mouseDClick alone sends no press, and item views want one.
void CanvasTest::doubleClick(QWidget* w, const QPoint& at) {
  QTest::mouseClick(w, Qt::LeftButton, {}, at);
  QTest::mouseDClick(w, Qt::LeftButton, {}, at);
  QTest::mouseRelease(w, Qt::LeftButton, {}, at);
}

void CanvasTest::addingANodeCreatesItsItemAndUndoRemovesIt() {
  addNode("loop", "EpisodeLoop", {10, 20});
  NodeItem* item = scene_->nodeItem("loop");
  QVERIFY(item);
  QCOMPARE(item->pos(), QPointF(10, 20));
  QCOMPARE(item->id(), QString("loop"));
  undo_->undo();
  QVERIFY(!scene_->nodeItem("loop"));
  QVERIFY(doc_->nodes().empty());
  undo_->redo();
  QVERIFY(scene_->nodeItem("loop"));
}

void CanvasTest::nodeShowsItsTypesPortsAndHelp() {
  addNode("q", "TabularQ", {0, 0});
  NodeItem* item = scene_->nodeItem("q");
  const NodeType* t = registry_.find("TabularQ");
  QCOMPARE(item->ports().size(), t->ports.size());
  QVERIFY(item->toolTip().contains("Q-learning on a table"));
  PortItem* state = item->port("state");
  PortItem* action = item->port("action");
  QVERIFY(state->isInput() && !state->isEvent());
  QVERIFY(!action->isInput() && action->isEvent());
  // In-ports left, out-ports right.
  QVERIFY(state->pos().x() < item->boundingRect().center().x());
  QVERIFY(action->pos().x() > item->boundingRect().center().x());
  QVERIFY(state->toolTip().contains("int"));
  QVERIFY(state->toolTip().contains("The current discrete state."));
  // Same type, same color; different types, different colors.
  addNode("walk", "ChainWalk", {300, 0});
  QCOMPARE(scene_->portItem("walk.state")->color(), state->color());
  QVERIFY(scene_->portItem("walk.reward")->color() != state->color());
}

void CanvasTest::draggingFromAnOutPortToAnInPortLinks() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  addNode("loop", "EpisodeLoop", {0, 250});
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  drag(portPos("walk.state"), portPos("q.state"));
  QVERIFY(hasLink("walk.state", "q.state"));
  QVERIFY(scene_->linkItem({"walk.state", "q.state"}));
  drag(portPos("loop.control_step"), portPos("q.step"));
  QVERIFY(hasLink("loop.control_step", "q.step"));
  QCOMPARE(refused.count(), 0);
  QCOMPARE(undo_->count(), 5);
  undo_->undo();
  QVERIFY(!hasLink("loop.control_step", "q.step"));
  QVERIFY(!scene_->linkItem({"loop.control_step", "q.step"}));
  // The link follows its node.
  LinkItem* l = scene_->linkItem({"walk.state", "q.state"});
  const QPointF before = l->path().pointAtPercent(1);
  undo_->push(new MoveNodesCommand(doc_.get(), {"q"}, {QPointF(350, 0)}, {QPointF(350, 100)}));
  QCOMPARE(l->path().pointAtPercent(1), before + QPointF(0, 100));
}

void CanvasTest::draggingFromAnInPortToAnOutPortLinksTheSameWay() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  drag(portPos("walk.act"), portPos("q.action"));
  QVERIFY(hasLink("q.action", "walk.act"));
}

void CanvasTest::droppingOnEmptyCanvasCancels() {
  addNode("walk", "ChainWalk", {0, 0});
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  const int items = scene_->items().size();
  drag(portPos("walk.state"), viewPos({600, 400}));
  // The quick add offers a linked node there; closed without a choice, nothing changes.
  QPointer<Palette> quick = view_->quickAdd();
  QVERIFY(quick);
  quick->close();
  QTRY_VERIFY(!quick);
  QVERIFY(doc_->links().empty());
  QCOMPARE(refused.count(), 0);
  QCOMPARE(scene_->items().size(), items);  // the rubber band is gone
  QCOMPARE(undo_->count(), 1);
  QVERIFY(scene_->nodeItem("walk")->pos() == QPointF(0, 0));
}

void CanvasTest::aDragRingsThePortsThatWouldTakeTheLink() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  QWidget* vp = view_->viewport();
  const QPoint from = portPos("walk.state");
  QTest::mousePress(vp, Qt::LeftButton, {}, from);
  QTest::mouseMove(vp, from + QPoint(100, 50));
  using D = PortItem::DropState;
  QCOMPARE(scene_->portItem("q.state")->dropState(), D::Accepts);
  QCOMPARE(scene_->portItem("q.step")->dropState(), D::None);    // an event slot
  QCOMPARE(scene_->portItem("walk.act")->dropState(), D::None);  // an action slot
  QCOMPARE(scene_->portItem("q.action")->dropState(), D::None);  // an output, like the start
  QTest::mouseMove(vp, portPos("q.state"));
  QCOMPARE(scene_->portItem("q.state")->dropState(), D::Hovered);
  QTest::keyClick(vp, Qt::Key_Escape);
  QCOMPARE(scene_->portItem("q.state")->dropState(), D::None);
  QTest::mouseRelease(vp, Qt::LeftButton, {}, portPos("q.state"));
  QVERIFY(doc_->links().empty());  // Escape cancelled the drag
}

void CanvasTest::aLinkOfDifferentTypesIsRefusedWithBothTypes() {
  addNode("loop", "EpisodeLoop", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  drag(portPos("loop.time"), portPos("q.state"));
  QVERIFY(doc_->links().empty());
  QCOMPARE(refused.count(), 1);
  const QString why = refused.front().front().toString();
  QVERIFY2(why.contains("real") && why.contains("int"), qPrintable(why));
  QVERIFY2(why.contains("loop.time") && why.contains("q.state"), qPrintable(why));
  QVERIFY(scene_->callout());
  QCOMPARE(scene_->callout()->text(), why);
  QVERIFY(scene_->callout()->isVisible());
}

void CanvasTest::aSignalIntoADataInPortIsRefused() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  drag(portPos("walk.end"), portPos("q.state"));
  QVERIFY(doc_->links().empty());
  QCOMPARE(refused.count(), 1);
  const QString why = refused.front().front().toString();
  QVERIFY2(why.contains("episode_end") && why.contains("int") && why.contains("signal"),
           qPrintable(why));
}

void CanvasTest::aSecondLinkIntoASingleInPortIsRefused() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("walk2", "ChainWalk", {0, 250});
  addNode("q", "TabularQ", {350, 0});
  link("walk.state", "q.state");
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  drag(portPos("walk2.state"), portPos("q.state"));
  QCOMPARE(doc_->links().size(), size_t(1));
  QCOMPARE(refused.count(), 1);
  drag(portPos("walk.state"), portPos("q.state"));
  QCOMPARE(refused.count(), 2);
  QVERIFY(refused.back().front().toString().contains("already linked"));
}

void CanvasTest::movingNodesIsOneUndoStep() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  link("walk.state", "q.state");
  scene_->nodeItem("walk")->setSelected(true);
  scene_->nodeItem("q")->setSelected(true);
  const int steps = undo_->count();
  // Press on the title of one selected node: both move.
  const QPoint grip = viewPos(QPointF(20, 15));
  drag(grip, grip + QPoint(80, 60));
  QCOMPARE(undo_->count(), steps + 1);
  const QPointF moved(80 / view_->zoom(), 60 / view_->zoom());
  QCOMPARE(doc_->node("walk")->pos, moved);
  QCOMPARE(doc_->node("q")->pos, QPointF(350, 0) + moved);
  undo_->undo();
  QCOMPARE(doc_->node("walk")->pos, QPointF(0, 0));
  QCOMPARE(doc_->node("q")->pos, QPointF(350, 0));
  QCOMPARE(scene_->nodeItem("walk")->pos(), QPointF(0, 0));
  QCOMPARE(scene_->nodeItem("q")->pos(), QPointF(350, 0));
  // A click that does not move pushes nothing.
  QTest::mouseClick(view_->viewport(), Qt::LeftButton, {}, grip);
  QCOMPARE(undo_->index(), steps);
}

void CanvasTest::rubberBandSelectsNodes() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  addNode("far", "Counter", {0, 500});
  drag(viewPos({-40, -40}), viewPos({600, 300}));
  QCOMPARE(scene_->selectedNodeIds(), (QStringList{"walk", "q"}));
  QCOMPARE(undo_->count(), 3);  // selecting is no edit
}

void CanvasTest::deleteAndUndoRestoreNodesAndLinks() {
  addNode("loop", "EpisodeLoop", {0, 250});
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  link("walk.state", "q.state");
  link("loop.control_step", "q.step");
  link("q.action", "walk.act");
  scene_->nodeItem("walk")->setSelected(true);
  view_->setFocus();
  QTest::keyClick(view_->viewport(), Qt::Key_Delete);
  QVERIFY(!doc_->node("walk"));
  QVERIFY(!scene_->nodeItem("walk"));
  QCOMPARE(doc_->links().size(), size_t(1));
  QVERIFY(!scene_->linkItem({"walk.state", "q.state"}));
  undo_->undo();
  QVERIFY(scene_->nodeItem("walk"));
  QCOMPARE(doc_->links().size(), size_t(3));
  QVERIFY(scene_->linkItem({"walk.state", "q.state"}));
  QVERIFY(scene_->linkItem({"q.action", "walk.act"}));
  QCOMPARE(scene_->portItem("q.state")->links().size(), size_t(1));
}

void CanvasTest::deletingALinkKeepsItsNodes() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  link("walk.state", "q.state");
  link("q.action", "walk.act");
  scene_->linkItem({"walk.state", "q.state"})->setSelected(true);
  scene_->deleteSelection();
  QCOMPARE(doc_->nodes().size(), size_t(2));
  QCOMPARE(doc_->links().size(), size_t(1));
  QVERIFY(hasLink("q.action", "walk.act"));
}

void CanvasTest::copyPasteGivesNewIdsAndKeepsInnerLinks() {
  addNode("loop", "EpisodeLoop", {0, 250});
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  undo_->push(new SetParamCommand(doc_.get(), "q", "states", Json(11)));
  link("walk.state", "q.state");
  link("loop.control_step", "q.step");
  scene_->nodeItem("walk")->setSelected(true);
  scene_->nodeItem("q")->setSelected(true);
  view_->setFocus();
  QTest::keyClick(view_->viewport(), Qt::Key_C, Qt::ControlModifier);
  const Json clip = Json::parse(QApplication::clipboard()->text().toStdString());
  QCOMPARE(clip["nodes"].size(), size_t(2));
  QCOMPARE(clip["links"].size(), size_t(1));  // loop is not copied, nor its link
  const int steps = undo_->count();
  QTest::keyClick(view_->viewport(), Qt::Key_V, Qt::ControlModifier);
  QCOMPARE(undo_->count(), steps + 1);
  QCOMPARE(doc_->nodes().size(), size_t(5));
  QCOMPARE(scene_->selectedNodeIds().size(), 2);
  const QStringList pasted = scene_->selectedNodeIds();
  for (const QString& id : pasted) QVERIFY(id != "walk" && id != "q");
  const DocNode* q2 = nullptr;
  const DocNode* walk2 = nullptr;
  for (const QString& id : pasted)
    (doc_->node(id)->type == "TabularQ" ? q2 : walk2) = doc_->node(id);
  QVERIFY(q2 && walk2);
  QCOMPARE(q2->pos, QPointF(380, 30));
  QCOMPARE(walk2->pos, QPointF(30, 30));
  QCOMPARE(q2->params["states"].get<int>(), 11);
  QVERIFY(hasLink(walk2->id + ".state", q2->id + ".state"));
  QVERIFY(scene_->linkItem({walk2->id + ".state", q2->id + ".state"}));
  QCOMPARE(doc_->links().size(), size_t(3));
  // Pasting again steps further and still finds fresh ids.
  const QStringList again = scene_->pasteJson(QApplication::clipboard()->text(), {60, 60});
  QCOMPARE(again.size(), 2);
  for (const QString& id : again) QVERIFY(!pasted.contains(id) && id != "walk" && id != "q");
  QCOMPARE(doc_->nodes().size(), size_t(7));
  undo_->undo();
  undo_->undo();
  QCOMPARE(doc_->nodes().size(), size_t(3));
  QCOMPARE(doc_->links().size(), size_t(2));
  QVERIFY(scene_->pasteJson("not json", {}).isEmpty());
}

void CanvasTest::duplicateOffsetsTheCopy() {
  addNode("counter", "Counter", {100, 100});
  scene_->nodeItem("counter")->setSelected(true);
  view_->setFocus();
  QTest::keyClick(view_->viewport(), Qt::Key_D, Qt::ControlModifier);
  QCOMPARE(doc_->nodes().size(), size_t(2));
  const QString id = scene_->selectedNodeIds().front();
  QVERIFY(id != "counter");
  QCOMPARE(doc_->node(id)->pos, QPointF(130, 130));
  scene_->selectAll();
  QCOMPARE(scene_->selectedNodeIds().size(), 2);
}

void CanvasTest::problemBadgesShowAndClear() {
  addNode("q", "TabularQ", {0, 0});
  addNode("walk", "ChainWalk", {300, 0});
  scene_->setProblems({{"q", {"parameter 'states' is required", "in-port 'state' is not linked"}}});
  NodeItem* q = scene_->nodeItem("q");
  QVERIFY(q->problemBadge());
  QVERIFY(q->problemBadge()->toolTip().contains("2 problems"));
  QVERIFY(q->problemBadge()->toolTip().contains("is not linked"));
  QVERIFY(!scene_->nodeItem("walk")->problemBadge());
  // Kept for a node that comes back.
  undo_->push(new RemoveItemsCommand(doc_.get(), {"q"}, {}));
  undo_->undo();
  QVERIFY(scene_->nodeItem("q")->problemBadge());
  scene_->setProblems({});
  QVERIFY(!scene_->nodeItem("q")->problemBadge());
}

void CanvasTest::renameMovesTheLinks() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  link("walk.state", "q.state");
  scene_->linkItem({"walk.state", "q.state"})->setSelected(true);
  undo_->push(new RenameNodeCommand(doc_.get(), "q", "learner"));
  QVERIFY(!scene_->nodeItem("q"));
  QCOMPARE(scene_->selectedLinks().size(), size_t(1));
  QCOMPARE(scene_->nodeItem("learner")->id(), QString("learner"));
  LinkItem* l = scene_->linkItem({"walk.state", "learner.state"});
  QVERIFY(l);
  QCOMPARE(l->to(), scene_->portItem("learner.state"));
  undo_->undo();
  QVERIFY(scene_->linkItem({"walk.state", "q.state"}));
}

void CanvasTest::resetRebuildsFromTheDocument() {
  addNode("stale", "Counter", {0, 0});
  QFile f(QStringLiteral(SKYGRAPH_SOURCE_DIR "/graphs/tutorial/chain_walk.json"));
  QVERIFY(f.open(QIODevice::ReadOnly));
  doc_->fromJson(Json::parse(f.readAll().toStdString()));
  QVERIFY(!scene_->nodeItem("stale"));
  QCOMPARE(scene_->nodeItem("learner")->pos(), QPointF(260, 0));
  int links = 0;
  for (QGraphicsItem* i : scene_->items()) links += i->type() == LinkItem::Type;
  QCOMPARE(links, 9);
  QVERIFY(scene_->linkItem({"learner.action", "walk.act"}));
}

void CanvasTest::unknownTypesAndPortsAreStillDrawn() {
  Json j = {{"skygraph", 1},
            {"nodes",
             {{{"id", "agent"}, {"type", "NoSuchAgent"}}, {{"id", "walk"}, {"type", "ChainWalk"}}}},
            {"links",
             {{{"from", "agent.act"}, {"to", "walk.act"}},
              {{"from", "walk.state"}, {"to", "agent.obs"}}}}};
  doc_->fromJson(j);
  NodeItem* agent = scene_->nodeItem("agent");
  QVERIFY(agent && !agent->isKnownType());
  QVERIFY(agent->port("act") && !agent->port("act")->isInput());
  QVERIFY(agent->port("obs") && agent->port("obs")->isInput());
  QVERIFY(scene_->linkItem({"agent.act", "walk.act"}));
  QVERIFY(scene_->linkItem({"walk.state", "agent.obs"}));
}

void CanvasTest::paletteFiltersAndRequests() {
  Palette p(registry_);
  p.setComposites({{"Agent", "A learner with its approximator."}});
  QVERIFY(p.visibleTypes().contains("Maze2D"));
  QVERIFY(p.visibleTypes().contains("Agent"));
  p.setFilter("maze");
  QVERIFY(p.visibleTypes().contains("RadialActions"));  // its help names the maze
  QVERIFY(!p.visibleTypes().contains("ChainWalk"));
  QCOMPARE(p.currentType(), QString("Maze2D"));  // a name match comes first
  QVERIFY(p.helpText().contains("navigation task"));
  p.setFilter("q-learning table");  // every word, anywhere in name, category or help
  QCOMPARE(p.visibleTypes(), QStringList{"TabularQ"});
  QSignalSpy requested(&p, &Palette::addRequested);
  QTest::keyClick(p.searchBox(), Qt::Key_Return);
  QCOMPARE(requested.count(), 1);
  QCOMPARE(requested.front().front().toString(), QString("TabularQ"));
  QTreeWidgetItem* tabular = p.tree()->currentItem();
  p.show();
  QVERIFY(QTest::qWaitForWindowExposed(&p));
  doubleClick(p.tree()->viewport(), p.tree()->visualItemRect(tabular).center());
  QCOMPARE(requested.count(), 2);
  p.setFilter("zzz-none");
  QVERIFY(p.visibleTypes().isEmpty());
  QCOMPARE(p.currentType(), QString());
}

void CanvasTest::quickAddOnDoubleClickAddsAtThatPlace() {
  const QPoint at = viewPos({200, 150});
  doubleClick(view_->viewport(), at);
  Palette* quick = view_->quickAdd();
  QVERIFY(quick);
  QCOMPARE(quick->mode(), Palette::Mode::Popup);
  QTest::keyClicks(quick->searchBox(), "counter");
  QTest::keyClick(quick->searchBox(), Qt::Key_Return);
  QTRY_VERIFY(!view_->quickAdd());  // closed and deleted
  QVERIFY(doc_->node("counter"));
  QCOMPARE(doc_->node("counter")->type, QString("Counter"));
  QCOMPARE(doc_->node("counter")->pos, view_->mapToScene(at));
  // A second one gets its own id.
  QCOMPARE(scene_->addNode("Counter", {0, 0}), QString("counter2"));
}

void CanvasTest::tabOpensQuickAddAndEscapeClosesIt() {
  view_->setFocus();
  QTest::keyClick(view_.get(), Qt::Key_Tab);
  QPointer<Palette> quick = view_->quickAdd();
  QVERIFY(quick);
  QVERIFY(quick->isVisible());
  QTest::keyClick(quick->searchBox(), Qt::Key_Escape);
  QTRY_VERIFY(!quick);
  QVERIFY(doc_->nodes().empty());
}

void CanvasTest::middleButtonAndSpaceDragPan() {
  addNode("walk", "ChainWalk", {0, 0});
  QWidget* vp = view_->viewport();
  const QPoint c = vp->rect().center();
  const QPointF before = view_->mapToScene(c);
  QTest::mousePress(vp, Qt::MiddleButton, {}, c);
  QTest::mouseMove(vp, c + QPoint(40, 30));
  QTest::mouseRelease(vp, Qt::MiddleButton, {}, c + QPoint(40, 30));
  QCOMPARE(view_->mapToScene(c), before - QPointF(40, 30));
  // Space + left drag pans too, and neither moves a node nor selects.
  view_->setFocus();
  QTest::keyPress(view_.get(), Qt::Key_Space);
  drag(viewPos({20, 15}), viewPos({20, 15}) + QPoint(-50, 0));
  QTest::keyRelease(view_.get(), Qt::Key_Space);
  QCOMPARE(view_->mapToScene(c), before - QPointF(-10, 30));
  QCOMPARE(doc_->node("walk")->pos, QPointF(0, 0));
  QCOMPARE(undo_->count(), 1);
}

void CanvasTest::wheelZoomKeepsThePointUnderTheMouse() {
  addNode("walk", "ChainWalk", {0, 0});
  const QPoint mouse(300, 200);
  const QPointF under = view_->mapToScene(mouse);
  QWheelEvent wheel(mouse, view_->viewport()->mapToGlobal(mouse), {}, {0, 240}, Qt::NoButton, {},
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(view_->viewport(), &wheel);
  QVERIFY(view_->zoom() > 1.4);
  const QPointF after = view_->mapToScene(mouse);
  QVERIFY2(
      (after - under).manhattanLength() < 2 / view_->zoom() + 1e-9,
      qPrintable(
          QString("%1,%2 vs %3,%4").arg(under.x()).arg(under.y()).arg(after.x()).arg(after.y())));
  for (int i = 0; i < 40; ++i) view_->zoomOut();
  QCOMPARE(view_->zoom(), GraphView::kMinZoom);
  view_->resetZoom();
  QCOMPARE(view_->zoom(), 1.0);
}

void CanvasTest::fitAllShowsEverythingAndMinimapAppearsWhenNeeded() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {2400, 1600});
  view_->resetZoom();
  view_->centerOn(0, 0);
  QTRY_VERIFY(view_->minimap()->isVisible());  // the scene reports changes from the event loop
  // A click in the minimap moves the view there.
  const QRectF target = scene_->nodeItem("q")->sceneBoundingRect();
  QTest::mouseClick(view_->minimap(), Qt::LeftButton, {},
                    view_->minimap()->toMap(target).center().toPoint());
  QVERIFY(view_->mapToScene(view_->viewport()->rect()).boundingRect().contains(target.center()));
  view_->fitAll();
  const QRectF visible = view_->mapToScene(view_->viewport()->rect()).boundingRect();
  QVERIFY(visible.contains(scene_->itemsBoundingRect()));
  QVERIFY(!view_->minimap()->isVisible());
}

// The canvas of the tutorial graph as a picture: written to the file named by
// SKYGRAPH_CANVAS_PNG to look at (else to a temporary folder), and probed where things must be:
// a linked port is filled with its type's colour, an unlinked one white.
void CanvasTest::renderToPng() {
  QTemporaryDir tmp;
  QString out = qEnvironmentVariable("SKYGRAPH_CANVAS_PNG");
  if (out.isEmpty()) out = tmp.filePath("canvas.png");
  QFile f(QStringLiteral(SKYGRAPH_SOURCE_DIR "/graphs/tutorial/chain_walk.json"));
  QVERIFY(f.open(QIODevice::ReadOnly));
  Json j = Json::parse(f.readAll().toStdString());
  j["ui"]["nodes"]["loop"] = {{"x", 0}, {"y", 40}};
  j["ui"]["nodes"]["learner"] = {{"x", 330}, {"y", 0}};
  j["ui"]["nodes"]["walk"] = {{"x", 660}, {"y", 60}};
  j["nodes"].push_back({{"id", "count"}, {"type", "Counter"}});
  j["ui"]["nodes"]["count"] = {{"x", 660}, {"y", 300}};
  j["links"].push_back({{"from", "walk.end"}, {"to", "count.tick"}});
  doc_->fromJson(j);
  scene_->setProblems({{"count", {"out-port 'count' is not read by any node"}}});
  scene_->nodeItem("learner")->setSelected(true);
  view_->resize(1100, 520);
  QTest::qWait(50);
  view_->fitAll();
  QSignalSpy refused(scene_.get(), &GraphScene::linkRefused);
  drag(portPos("loop.time"), portPos("learner.state"));
  QCOMPARE(refused.count(), 1);
  QTest::qWait(50);
  QVERIFY(view_->grab().save(out));
  const QImage shot = view_->viewport()->grab().toImage();
  auto colorDistance = [](const QColor& a, const QColor& b) {
    return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) + std::abs(a.blue() - b.blue());
  };
  // A port's mark has a radius of 5 scene units; an unlinked one is a white ring around a dot of
  // 0.45 of it in its colour. Probed at its centre and at 0.72 of the radius (learner.state is
  // left out: the refused drag ended on it, and its refusal is drawn there).
  auto ring = [&](const char* label) {
    return viewPos(scene_->portItem(label)->anchor() + QPointF(0.72 * 5.0, 0));
  };
  for (const char* linked : {"walk.state", "walk.reward", "loop.control_step"}) {
    const QColor c = shot.pixelColor(portPos(linked)), r = shot.pixelColor(ring(linked));
    const QColor want = scene_->portItem(linked)->color();
    QVERIFY2(colorDistance(c, want) < 40 && colorDistance(r, want) < 40,
             qPrintable(QString(linked) + " " + c.name() + " " + r.name() + " " + want.name()));
  }
  const QColor dot = shot.pixelColor(portPos("loop.return")), white = shot.pixelColor(ring("loop.return"));
  QVERIFY2(colorDistance(dot, scene_->portItem("loop.return")->color()) < 40, qPrintable(dot.name()));
  // At this zoom the ring is a pixel or two wide and blends at its edges: near white, far from the dot.
  QVERIFY2(white.lightness() > 200 && colorDistance(white, dot) > 150, qPrintable(white.name()));
  // Closer in, the rest of the graph is in the minimap.
  view_->setZoom(1.8, portPos("learner.state"));
  QTest::qWait(50);
  QVERIFY(view_->minimap()->isVisible());
  QVERIFY(view_->grab().save(QString(out).replace(".png", "-zoomed.png")));
}

}  // namespace skygraph::app

QTEST_MAIN(skygraph::app::CanvasTest)
#include "canvas_test.moc"
