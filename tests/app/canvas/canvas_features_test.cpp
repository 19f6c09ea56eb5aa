// The canvas features users of other node editors expect: palette drag and drop, link-to-empty
// quick add, auto-layout and arrange, routed links, the minimap's corner, context menus, find,
// export, the empty-canvas hint, dark-theme contrast and presentation scale.
#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QDir>
#include <QFile>
#include <QHash>
#include <QInputDialog>
#include <QLineEdit>
#include <QMenu>
#include <QMimeData>
#include <QPainter>
#include <QSignalSpy>
#include <QSvgRenderer>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>
#include <QXmlStreamReader>
#include <memory>

#include "app/canvas/auto_layout.h"
#include "app/canvas/canvas_colors.h"
#include "app/canvas/find_bar.h"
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
#include "tests/support/shipped_graphs.h"

namespace skygraph::app {

class CanvasFeaturesTest : public test::CanvasFixture {
  Q_OBJECT

 private slots:
  void initTestCase();
  void init() { QVERIFY(openCanvas()); }
  void cleanup() { closeCanvas(); }

  void dragFromThePaletteAddsTheNodeWhereDropped();
  void aLinkLetGoOnEmptyCanvasOffersTheTypesThatTakeIt();
  void aLinkFromAnInPortOffersSources();
  void autoLayoutFlowsLeftToRightInOneUndoStep();
  void alignAndDistributeTheSelection();
  void linksDetourAroundNodesInTheWay();
  void eventLinksCanBeFadedOrHidden();
  void theMinimapNeverCoversANode();
  void theMinimapCanBeTurnedOff();
  void canvasContextMenu();
  void nodeContextMenu();
  void portAndLinkContextMenus();
  void findByIdTypeAndParameter();
  void findBarSelectsAndCentresMatches();
  void exportPngAndSvg();
  void anEmptyCanvasSaysHowToStart();
  void darkThemeTextIsReadable();
  void presentationScaleKeepsLabelsReadableAtFit();
  void screenshots();

 private:
  void loadGraph(const QString& relative);
  QMenu* openMenuAt(const QPoint& view_pos);
  static QAction* action(QMenu* menu, const QString& name);
  static QStringList shippedGraphs();
  static QString shotDir();

};

namespace {

// The darkest or brightest pixel against the most common one: the ink of the text against its
// ground, as antialiasing only ever softens the glyphs' edges towards the ground.
double inkContrast(const QImage& image, const QRect& area) {
  QHash<QRgb, int> counts;
  const QRect r = area.intersected(image.rect());
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) ++counts[image.pixel(x, y) | 0xff000000];
  QRgb ground = 0;
  int most = -1;
  for (auto it = counts.cbegin(); it != counts.cend(); ++it)
    if (it.value() > most) {
      most = it.value();
      ground = it.key();
    }
  double best = 1;
  for (auto it = counts.cbegin(); it != counts.cend(); ++it)
    best = std::max(best, contrastRatio(QColor(it.key()), QColor(ground)));
  return best;
}

QPalette darkPalette() {
  QPalette p;
  p.setColor(QPalette::Window, QColor(45, 45, 48));
  p.setColor(QPalette::Base, QColor(30, 30, 32));
  p.setColor(QPalette::Text, QColor(230, 230, 230));
  p.setColor(QPalette::WindowText, QColor(230, 230, 230));
  p.setColor(QPalette::Button, QColor(45, 45, 48));
  p.setColor(QPalette::ButtonText, QColor(230, 230, 230));
  return p;
}

}  // namespace

void CanvasFeaturesTest::initTestCase() {
  registerAllNodes(registry_);
  QDir().mkpath(shotDir());
}

QString CanvasFeaturesTest::shotDir() {
  return "/tmp/canvas_shots";
}

void CanvasFeaturesTest::loadGraph(const QString& relative) {
  const QString error = doc_->load(QStringLiteral(SKYGRAPH_SOURCE_DIR "/graphs/") + relative);
  QVERIFY2(error.isEmpty(), qPrintable(error));
  QCoreApplication::processEvents();
}

QStringList CanvasFeaturesTest::shippedGraphs() {
  QStringList out;  // relative to graphs/
  const std::filesystem::path graphs = std::filesystem::path(SKYGRAPH_SOURCE_DIR) / "graphs";
  for (const auto& f : test::shippedGraphFiles())
    out << QString::fromStdString(f.lexically_relative(graphs).string());
  return out;
}

QMenu* CanvasFeaturesTest::openMenuAt(const QPoint& view_pos) {
  QContextMenuEvent event(QContextMenuEvent::Mouse, view_pos,
                          view_->viewport()->mapToGlobal(view_pos));
  QApplication::sendEvent(view_->viewport(), &event);
  return view_->contextMenu();
}

QAction* CanvasFeaturesTest::action(QMenu* menu, const QString& name) {
  for (QAction* a : menu->actions())
    if (a->objectName() == name) return a;
  return nullptr;
}

void CanvasFeaturesTest::dragFromThePaletteAddsTheNodeWhereDropped() {
  Palette palette(registry_);
  QTreeWidget* tree = palette.tree();
  QVERIFY(tree->dragEnabled());
  const QList<QTreeWidgetItem*> found = tree->findItems("Counter", Qt::MatchExactly | Qt::MatchRecursive);
  QCOMPARE(found.size(), 1);
  // What QAbstractItemView::startDrag hands to the QDrag.
  const QModelIndex index = tree->indexFromItem(found.front());
  std::unique_ptr<QMimeData> mime(tree->model()->mimeData({index}));
  QVERIFY(mime);
  QVERIFY(mime->hasFormat(Palette::kMimeType));
  QCOMPARE(Palette::typeFrom(mime.get()), QString("Counter"));
  // A category heading is no type to drag.
  QVERIFY(!(tree->topLevelItem(0)->flags() & Qt::ItemIsDragEnabled));

  QWidget* vp = view_->viewport();
  const QPoint at(400, 300);
  QDragEnterEvent enter(at, Qt::CopyAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(vp, &enter);
  QVERIFY(enter.isAccepted());
  QDragMoveEvent move(at, Qt::CopyAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(vp, &move);
  QVERIFY(move.isAccepted());
  QDropEvent drop(at, Qt::CopyAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(vp, &drop);
  QVERIFY(drop.isAccepted());
  QVERIFY(doc_->node("counter"));
  QCOMPARE(doc_->node("counter")->type, QString("Counter"));
  QVERIFY(scene_->nodeRect("counter").contains(view_->mapToScene(at)));
  QCOMPARE(undo_->count(), 1);
  undo_->undo();
  QVERIFY(doc_->nodes().empty());

  // Text from elsewhere is not a node type.
  QMimeData text;
  text.setText("Counter");
  QDragEnterEvent other(at, Qt::CopyAction, &text, Qt::LeftButton, Qt::NoModifier);
  other.setAccepted(false);
  QApplication::sendEvent(vp, &other);
  QVERIFY(!other.isAccepted());
}

void CanvasFeaturesTest::aLinkLetGoOnEmptyCanvasOffersTheTypesThatTakeIt() {
  addNode("walk", "ChainWalk", {0, 0});
  const int steps = undo_->count();
  const QPoint drop = viewPos({500, 200});
  drag(portPos("walk.state"), drop);
  QVERIFY(doc_->links().empty());
  Palette* quick = view_->quickAdd();
  QVERIFY(quick);
  const QStringList offered = quick->visibleTypes();
  QVERIFY(offered.contains("TabularQ"));
  QVERIFY(offered.size() < int(registry_.all().size()));
  // Each offered type takes the link by the engine's rule, and none left out would.
  for (const NodeType& t : registry_.all()) {
    const QString name = QString::fromStdString(t.info.name);
    QCOMPARE(offered.contains(name), !scene_->acceptingPort(name, "walk.state").isEmpty());
  }
  QVERIFY(quick->searchBox()->placeholderText().contains("walk.state"));
  QTest::keyClicks(quick->searchBox(), "TabularQ");
  QTest::keyClick(quick->searchBox(), Qt::Key_Return);
  QTRY_VERIFY(!view_->quickAdd());
  QVERIFY(doc_->node("tabularq"));
  QVERIFY(hasLink("walk.state", "tabularq.state"));
  QCOMPARE(undo_->count(), steps + 1);
  // The new port is where the link was let go.
  QVERIFY((scene_->portItem("tabularq.state")->anchor() - view_->mapToScene(drop)).manhattanLength() < 2);
  undo_->undo();
  QVERIFY(!doc_->node("tabularq"));
  QVERIFY(doc_->links().empty());
}

void CanvasFeaturesTest::aLinkFromAnInPortOffersSources() {
  addNode("q", "TabularQ", {500, 0});
  drag(portPos("q.state"), viewPos({100, 100}));
  Palette* quick = view_->quickAdd();
  QVERIFY(quick);
  QVERIFY(quick->visibleTypes().contains("ChainWalk"));
  QVERIFY(!quick->visibleTypes().contains("TabularQ") ||
          !scene_->acceptingPort("TabularQ", "q.state").isEmpty());
  QTest::keyClicks(quick->searchBox(), "ChainWalk");
  QTest::keyClick(quick->searchBox(), Qt::Key_Return);
  QTRY_VERIFY(!view_->quickAdd());
  QVERIFY(hasLink("chainwalk.state", "q.state"));
  // A link let go on a node is a miss, not a request.
  drag(portPos("chainwalk.reward"), viewPos(scene_->nodeRect("q").center()));
  QVERIFY(!view_->quickAdd());
}

void CanvasFeaturesTest::autoLayoutFlowsLeftToRightInOneUndoStep() {
  loadGraph("maze2d/dcob.json");
  // Scrambled first, so that the layout has work to do.
  QStringList ids;
  std::vector<QPointF> from, to;
  int i = 0;
  for (const DocNode& n : doc_->nodes()) {
    ids << n.id;
    from.push_back(n.pos);
    to.push_back(QPointF((i * 7 % 5) * 60, (i * 3 % 4) * 50));
    ++i;
  }
  undo_->push(new MoveNodesCommand(doc_.get(), ids, from, to));
  const int steps = undo_->count();
  QAction* layout = view_->arrangeActions().front();
  QCOMPARE(layout->objectName(), QString("autoLayout"));
  layout->trigger();
  QCOMPARE(undo_->count(), steps + 1);
  // No overlaps.
  std::vector<QRectF> rects;
  for (const DocNode& n : doc_->nodes()) rects.push_back(scene_->nodeRect(n.id));
  for (size_t a = 0; a < rects.size(); ++a)
    for (size_t b = a + 1; b < rects.size(); ++b) QVERIFY(!rects[a].intersects(rects[b]));
  // Every data link that is not part of a cycle goes left to right.
  auto nodeOf = [](const QString& label) { return label.left(label.lastIndexOf('.')); };
  auto reaches = [&](const QString& start, const QString& goal) {
    QStringList todo{start}, seen;
    while (!todo.isEmpty()) {
      const QString v = todo.takeLast();
      if (v == goal) return true;
      if (seen.contains(v)) continue;
      seen << v;
      for (const DocLink& l : doc_->links())
        if (nodeOf(l.from) == v && !scene_->portItem(l.from)->isEvent()) todo << nodeOf(l.to);
    }
    return false;
  };
  int forward = 0;
  for (const DocLink& l : doc_->links()) {
    if (scene_->portItem(l.from)->isEvent() || reaches(nodeOf(l.to), nodeOf(l.from))) continue;
    QVERIFY2(scene_->nodeRect(nodeOf(l.from)).right() < scene_->nodeRect(nodeOf(l.to)).left(),
             qPrintable(l.from + " -> " + l.to));
    ++forward;
  }
  QVERIFY2(forward >= 3, qPrintable(QString::number(forward)));
  // The loop only sends events: it does not push the maze a column right.
  QVERIFY(scene_->nodeRect("maze").left() <= scene_->nodeRect("bf").left());
  QVERIFY(scene_->nodeRect("maze").left() < scene_->nodeRect("learner").left());
  // Deterministic: laying out again changes nothing, and adds no step.
  layout->trigger();
  QCOMPARE(undo_->count(), steps + 1);
  undo_->undo();
  for (int k = 0; k < ids.size(); ++k) QCOMPARE(doc_->node(ids[k])->pos, to[k]);
}

void CanvasFeaturesTest::alignAndDistributeTheSelection() {
  addNode("a", "Counter", {0, 0});
  addNode("b", "Counter", {130, 200});
  addNode("c", "Counter", {400, 90});
  for (const char* id : {"a", "b", "c"}) scene_->nodeItem(id)->setSelected(true);
  const int steps = undo_->count();
  scene_->alignSelection(GraphScene::Align::Top);
  QCOMPARE(undo_->count(), steps + 1);
  for (const char* id : {"a", "b", "c"}) QCOMPARE(doc_->node(id)->pos.y(), 0.0);
  scene_->alignSelection(GraphScene::Align::Left);
  QCOMPARE(undo_->count(), steps + 2);  // not merged into the last
  for (const char* id : {"a", "b", "c"}) QCOMPARE(doc_->node(id)->pos.x(), 0.0);
  undo_->undo();
  QCOMPARE(doc_->node("c")->pos, QPointF(400, 0));
  // Distribute: equal gaps, the ends stay.
  undo_->push(new MoveNodesCommand(doc_.get(), {"b"}, {QPointF(130, 0)}, {QPointF(330, 0)}));
  scene_->distributeSelection(Qt::Horizontal);
  const QRectF a = scene_->nodeRect("a"), b = scene_->nodeRect("b"), c = scene_->nodeRect("c");
  QCOMPARE(a.left(), 0.0);
  QCOMPARE(c.left(), 400.0);
  QVERIFY(std::abs((b.left() - a.right()) - (c.left() - b.right())) <= 1);
  // Through the actions the window puts in its menu.
  QStringList names;
  for (QAction* act : view_->arrangeActions()) names << act->objectName();
  QVERIFY(names.contains("alignLeft") && names.contains("distributeVertically"));
}

void CanvasFeaturesTest::linksDetourAroundNodesInTheWay() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {700, 0});
  link("walk.state", "q.state");
  addNode("block", "Counter", {330, -40});
  scene_->rerouteLinks();
  LinkItem* l = scene_->linkItem({"walk.state", "q.state"});
  const QRectF block = scene_->nodeRect("block");
  for (int i = 0; i <= 100; ++i) QVERIFY(!block.contains(l->path().pointAtPercent(i / 100.0)));
  QVERIFY(l->path().pointAtPercent(0) == scene_->portItem("walk.state")->anchor());
  QVERIFY(l->path().pointAtPercent(1) == scene_->portItem("q.state")->anchor());
  // Moving the obstacle away straightens the link again, from the event loop.
  undo_->push(new MoveNodesCommand(doc_.get(), {"block"}, {QPointF(330, -40)}, {QPointF(330, 600)}));
  QTRY_VERIFY(l->path().boundingRect().height() < 40);
}

void CanvasFeaturesTest::eventLinksCanBeFadedOrHidden() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {350, 0});
  addNode("loop", "EpisodeLoop", {0, 250});
  link("walk.state", "q.state");
  link("loop.control_step", "q.step");
  LinkItem* data = scene_->linkItem({"walk.state", "q.state"});
  LinkItem* event = scene_->linkItem({"loop.control_step", "q.step"});
  QAction* fade = nullptr;
  QAction* hide = nullptr;
  QAction* show = nullptr;
  for (QAction* a : view_->viewActions()) {
    if (a->objectName() == "fadeEventLinks") fade = a;
    if (a->objectName() == "hideEventLinks") hide = a;
    if (a->objectName() == "showEventLinks") show = a;
  }
  QVERIFY(fade && hide && show && show->isChecked());
  fade->trigger();
  QVERIFY(event->isFaded() && event->isVisible());
  QVERIFY(!data->isFaded());
  hide->trigger();
  QVERIFY(!event->isVisible() && data->isVisible());
  QVERIFY(!show->isChecked());
  // A hidden link is not selected with everything else, so Delete cannot take it unseen.
  scene_->selectAll();
  QVERIFY(!event->isSelected() && data->isSelected());
  scene_->clearSelection();
  // New event links follow the setting.
  link("walk.end", "q.episode_end");
  if (LinkItem* added = scene_->linkItem({"walk.end", "q.episode_end"})) QVERIFY(!added->isVisible());
  show->trigger();
  QVERIFY(event->isVisible() && !event->isFaded());
}

void CanvasFeaturesTest::theMinimapNeverCoversANode() {
  int shown = 0;
  for (const QString& g : shippedGraphs()) {
    loadGraph(g);
    for (double scale : {1.0, 1.5}) {
      view_->setPresentationScale(scale);
      for (int zoomed = 0; zoomed < 2; ++zoomed) {
        view_->fitAll();
        if (zoomed) view_->setZoom(1.2, view_->viewport()->rect().center());
        QCoreApplication::processEvents();
        Minimap* map = view_->minimap();
        if (!map->isVisible()) continue;
        ++shown;
        for (const DocNode& n : doc_->nodes()) {
          const QRect r = view_->mapFromScene(scene_->nodeRect(n.id)).boundingRect();
          QVERIFY2(!r.intersects(map->geometry()), qPrintable(g + ": " + n.id));
        }
      }
    }
    view_->setPresentationScale(1.0);
  }
  QVERIFY(shown > 0);  // the check did look at a minimap
}

void CanvasFeaturesTest::theMinimapCanBeTurnedOff() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {2400, 1600});
  view_->resetZoom();
  view_->centerOn(1200, 800);
  QTRY_VERIFY(view_->minimap()->isVisible());
  QAction* toggle = view_->viewActions().front();
  QCOMPARE(toggle->objectName(), QString("showMinimap"));
  toggle->trigger();
  QVERIFY(!view_->isMinimapEnabled());
  QVERIFY(!view_->minimap()->isVisible());
  view_->setZoom(0.5, view_->viewport()->rect().center());
  QVERIFY(!view_->minimap()->isVisible());
  toggle->trigger();
  QVERIFY(view_->minimap()->isVisible());
}

void CanvasFeaturesTest::canvasContextMenu() {
  addNode("walk", "ChainWalk", {0, 0});
  QMenu* menu = openMenuAt(viewPos({600, 500}));
  QVERIFY(menu);
  QCOMPARE(menu->objectName(), QString("canvasMenu"));
  for (const char* name : {"addNode", "paste", "selectAll", "autoLayout", "fit"})
    QVERIFY2(action(menu, name), name);
  action(menu, "selectAll")->trigger();
  QVERIFY(scene_->nodeItem("walk")->isSelected());
  menu->close();
  menu = openMenuAt(viewPos({600, 500}));
  action(menu, "addNode")->trigger();
  QVERIFY(view_->quickAdd());
  view_->quickAdd()->close();
  // Paste lands at the clipboard's positions.
  scene_->copySelection();
  menu = openMenuAt(viewPos({600, 500}));
  QVERIFY(action(menu, "paste")->isEnabled());
  action(menu, "paste")->trigger();
  QCOMPARE(doc_->nodes().size(), size_t(2));
}

void CanvasFeaturesTest::nodeContextMenu() {
  addNode("walk", "ChainWalk", {0, 0});
  const QPoint on_node = viewPos(scene_->nodeRect("walk").center());
  QMenu* menu = openMenuAt(on_node);
  QCOMPARE(menu->objectName(), QString("nodeMenu"));
  QVERIFY(scene_->nodeItem("walk")->isSelected());  // what the menu acts on
  QVERIFY(!action(menu, "openComposite"));
  QSignalSpy help(view_.get(), &GraphView::helpRequested);
  action(menu, "nodeHelp")->trigger();
  QCOMPARE(help.count(), 1);
  QCOMPARE(help.front().front().toString(), QString("ChainWalk"));
  // F1 does the same on the selected node.
  view_->setFocus();
  QTest::keyClick(view_.get(), Qt::Key_F1);
  QCOMPARE(help.count(), 2);

  menu = openMenuAt(on_node);
  action(menu, "renameNode")->trigger();
  QInputDialog* dialog = view_->renameDialog();
  QVERIFY(dialog);
  dialog->setTextValue("walk two");  // refused: a space
  dialog->accept();
  QTRY_VERIFY(view_->renameDialog() && view_->renameDialog() != dialog);
  dialog = view_->renameDialog();
  QVERIFY(dialog->labelText().contains("letter"));
  dialog->setTextValue("world");
  dialog->accept();
  QVERIFY(doc_->node("world"));
  QVERIFY(!doc_->node("walk"));

  menu = openMenuAt(on_node);
  action(menu, "duplicateNode")->trigger();
  QCOMPARE(doc_->nodes().size(), size_t(2));
  const int steps = undo_->count();
  // The copy lies on top of the original, so the menu is the copy's, and selects only it.
  menu = openMenuAt(on_node);
  QCOMPARE(scene_->selectedNodeIds().size(), 1);
  const QString target = scene_->selectedNodeIds().front();
  action(menu, "deleteNode")->trigger();
  QVERIFY(!doc_->node(target));
  QCOMPARE(doc_->nodes().size(), size_t(1));
  QCOMPARE(undo_->count(), steps + 1);
}

void CanvasFeaturesTest::portAndLinkContextMenus() {
  addNode("walk", "ChainWalk", {0, 0});
  addNode("q", "TabularQ", {400, 0});
  addNode("q2", "TabularQ", {400, 300});
  link("walk.state", "q.state");
  link("walk.state", "q2.state");
  QMenu* menu = openMenuAt(portPos("walk.state"));
  QCOMPARE(menu->objectName(), QString("portMenu"));
  const int steps = undo_->count();
  action(menu, "disconnectPort")->trigger();
  QVERIFY(doc_->links().empty());
  QCOMPARE(undo_->count(), steps + 1);
  undo_->undo();
  QCOMPARE(doc_->links().size(), size_t(2));

  menu = openMenuAt(portPos("walk.reward"));
  QVERIFY(!action(menu, "disconnectPort")->isEnabled());
  action(menu, "addLinkedNode")->trigger();
  QVERIFY(view_->quickAdd());
  QVERIFY(!view_->quickAdd()->visibleTypes().isEmpty());
  view_->quickAdd()->close();

  LinkItem* l = scene_->linkItem({"walk.state", "q2.state"});
  const QPointF mid = l->path().pointAtPercent(0.5);
  menu = openMenuAt(viewPos(mid));
  QCOMPARE(menu->objectName(), QString("linkMenu"));
  action(menu, "deleteLink")->trigger();
  QVERIFY(!hasLink("walk.state", "q2.state"));
  QVERIFY(hasLink("walk.state", "q.state"));
}

void CanvasFeaturesTest::findByIdTypeAndParameter() {
  loadGraph("maze2d/dcob.json");
  QCOMPARE(scene_->find("learner"), QStringList{"learner"});
  QVERIFY(scene_->find("QLambda").contains("learner"));
  QVERIFY(scene_->find("").isEmpty());
  // A parameter value: the first string parameter of any node.
  QString value, owner;
  for (const DocNode& n : doc_->nodes())
    for (auto it = n.params.begin(); it != n.params.end() && value.isEmpty(); ++it)
      if (it->is_string() && it->get<std::string>().size() > 3) {
        value = QString::fromStdString(it->get<std::string>());
        owner = n.id;
      }
  if (value.isEmpty()) {
    undo_->push(new SetParamCommand(doc_.get(), "bf", "note", Json("gaussian-wide")));
    value = "gaussian-wide";
    owner = "bf";
  }
  QVERIFY2(scene_->find(value).contains(owner), qPrintable(value));
  QVERIFY(scene_->find("no-such-thing-anywhere").isEmpty());
}

void CanvasFeaturesTest::findBarSelectsAndCentresMatches() {
  loadGraph("maze2d/dcob.json");
  view_->resetZoom();
  FindBar bar(view_.get());
  bar.show();
  bar.activate();
  QTest::keyClicks(bar.field(), "q");  // q, learner (QLambda), LinearQ...
  QVERIFY(bar.matches().size() >= 2);
  QTest::keyClick(bar.field(), Qt::Key_Return);
  const QString first = bar.matches().front();
  QCOMPARE(scene_->selectedNodeIds(), QStringList{first});
  const QPointF centre = view_->mapToScene(view_->viewport()->rect().center());
  QVERIFY((centre - scene_->nodeItem(first)->sceneBoundingRect().center()).manhattanLength() < 4);
  QTest::keyClick(bar.field(), Qt::Key_F3);
  QCOMPARE(scene_->selectedNodeIds(), QStringList{bar.matches()[1]});
  QVERIFY(bar.status().startsWith("2 of"));
  QTest::keyClick(bar.field(), Qt::Key_F3, Qt::ShiftModifier);
  QCOMPARE(scene_->selectedNodeIds(), QStringList{first});
  QSignalSpy closed(&bar, &FindBar::closed);
  QTest::keyClick(bar.field(), Qt::Key_Escape);
  QCOMPARE(closed.count(), 1);
  QVERIFY(!bar.isVisible());
}

void CanvasFeaturesTest::exportPngAndSvg() {
  loadGraph("maze2d/dcob.json");
  scene_->nodeItem("maze")->setSelected(true);
  const QString png = shotDir() + "/export-dcob.png";
  const QString svg = shotDir() + "/export-dcob.svg";
  QVERIFY(view_->exportImage(png, 2.0));
  QVERIFY(view_->exportImage(svg));
  QVERIFY(scene_->nodeItem("maze")->isSelected());  // the selection is given back
  const QRectF source = view_->exportRect();
  QImage image(png);
  QCOMPARE(image.size(), (source.size() * 2).toSize());
  // The colored band at the top of each node is in the picture where the node is.
  for (const DocNode& n : doc_->nodes()) {
    const QRectF r = scene_->nodeRect(n.id);
    const QPointF band = (QPointF(r.center().x(), r.top() + 2.5) - source.topLeft()) * 2;
    const QColor want = categoryColor(QString::fromStdString(registry_.find(n.type.toStdString())->info.category));
    const QColor got = image.pixelColor(band.toPoint());
    QVERIFY2(std::abs(got.red() - want.red()) + std::abs(got.green() - want.green()) +
                     std::abs(got.blue() - want.blue()) < 30,
             qPrintable(n.id));
  }
  QSvgRenderer renderer(svg);
  QVERIFY(renderer.isValid());
  QFile f(svg);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QXmlStreamReader xml(&f);
  QString text;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isCharacters()) text += xml.text();
  }
  QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
  for (const DocNode& n : doc_->nodes()) QVERIFY2(text.contains(n.id), qPrintable(n.id));
  // Nothing to export, nothing written.
  doc_->clear();
  QVERIFY(!view_->exportImage(shotDir() + "/empty.png"));
}

void CanvasFeaturesTest::anEmptyCanvasSaysHowToStart() {
  QVERIFY(GraphView::emptyHint().contains("Tab"));
  const QImage empty = view_->viewport()->grab().toImage();
  addNode("walk", "ChainWalk", {5000, 5000});  // out of sight: only the hint goes
  QCoreApplication::processEvents();
  const QImage with_node = view_->viewport()->grab().toImage();
  const QRect middle(empty.width() / 4, empty.height() / 2 - 30, empty.width() / 2, 60);
  int differing = 0;
  for (int y = middle.top(); y <= middle.bottom(); ++y)
    for (int x = middle.left(); x <= middle.right(); ++x)
      differing += empty.pixel(x, y) != with_node.pixel(x, y);
  QVERIFY2(differing > 300, qPrintable(QString::number(differing)));
  empty.save(shotDir() + "/empty-canvas.png");
}

void CanvasFeaturesTest::darkThemeTextIsReadable() {
  const QPalette light = QApplication::palette();
  QApplication::setPalette(darkPalette());
  // The canvas: the title and the port labels on their card.
  addNode("walk", "ChainWalk", {0, 0});
  view_->resetZoom();
  view_->centerOn(scene_->nodeRect("walk").center());
  QCoreApplication::processEvents();
  const QImage canvas = view_->viewport()->grab().toImage();
  const QRectF card = scene_->nodeRect("walk");
  const QRect title = view_->mapFromScene(QRectF(card.left() + 12, card.top() + 10, 60, 20)).boundingRect();
  QVERIFY2(inkContrast(canvas, title) >= 4.5, "node title");
  PortItem* port = scene_->portItem("walk.state");
  const QRect label = view_->mapFromScene(port->mapRectToScene(QRectF(-60, -7, 50, 14))).boundingRect();
  QVERIFY2(inkContrast(canvas, label) >= 4.5, "port label");
  canvas.save(shotDir() + "/dark-node.png");
  // The empty-canvas hint.
  doc_->clear();
  QCoreApplication::processEvents();
  const QImage hint = view_->viewport()->grab().toImage();
  QVERIFY2(inkContrast(hint, QRect(hint.width() / 4, hint.height() / 2 - 25, hint.width() / 2, 50)) >= 4.5, "hint");

  // The palette: category headings and the search field's placeholder.
  Palette palette(registry_);
  palette.resize(300, 500);
  palette.show();
  QVERIFY(QTest::qWaitForWindowExposed(&palette));
  const QImage shot = palette.grab().toImage();
  shot.save(shotDir() + "/dark-palette.png");
  QTreeWidget* tree = palette.tree();
  for (int i = 0; i < tree->topLevelItemCount() && i < 6; ++i) {
    QTreeWidgetItem* cat = tree->topLevelItem(i);
    QRect r = tree->visualItemRect(cat);
    if (!r.isValid()) continue;
    r.moveTopLeft(tree->viewport()->mapTo(&palette, r.topLeft()));
    r.setWidth(std::min(r.width(), tree->fontMetrics().horizontalAdvance(cat->text(0)) + 30));
    QVERIFY2(inkContrast(shot, r) >= 4.5, qPrintable(cat->text(0)));
  }
  QLineEdit* search = palette.searchBox();
  QRect field = search->rect().adjusted(4, 3, -30, -3);
  field.moveTopLeft(search->mapTo(&palette, field.topLeft()));
  QVERIFY2(inkContrast(shot, field) >= 4.5, "placeholder");
  QApplication::setPalette(light);
}

void CanvasFeaturesTest::presentationScaleKeepsLabelsReadableAtFit() {
  addNode("walk", "ChainWalk", {0, 0});
  const QRectF plain = scene_->nodeRect("walk");
  view_->fitAll();
  const double plain_zoom = view_->zoom();
  QAction* presenting = view_->viewActions().back();
  QCOMPARE(presenting->objectName(), QString("presentationMode"));
  presenting->trigger();
  QCOMPARE(view_->presentationScale(), 1.5);
  // Closer, not larger nodes: nothing moves onto its neighbour, and the file does not change.
  QVERIFY(std::abs(view_->zoom() - 1.5 * plain_zoom) < 1e-6);
  QCOMPARE(scene_->nodeRect("walk"), plain);
  QCOMPARE(doc_->node("walk")->pos, QPointF(0, 0));
  const double text_px = NodeItem::kSmallestTextPoints * view_->logicalDpiY() / 72.0;
  for (const QString& g : shippedGraphs()) {
    loadGraph(g);
    view_->fitAll();
    QVERIFY2(view_->zoom() * text_px >= GraphView::kMinLabelPixels - 1e-6, qPrintable(g));
    // The start of the graph is in sight.
    const QRectF visible = view_->mapToScene(view_->viewport()->rect()).boundingRect();
    QVERIFY2(visible.left() <= scene_->itemsBoundingRect().left(), qPrintable(g));
  }
  presenting->trigger();
  QCOMPARE(view_->presentationScale(), 1.0);
  view_->fitAll();
  QVERIFY(view_->mapToScene(view_->viewport()->rect()).boundingRect().contains(scene_->itemsBoundingRect()));
}

// Pictures to look at: a shipped graph after auto-layout in both themes, menus, the quick add.
void CanvasFeaturesTest::screenshots() {
  const QString dir = shotDir();
  loadGraph("maze2d/dcob.json");
  view_->resize(1300, 760);
  scene_->autoLayout();
  view_->fitAll();
  QCoreApplication::processEvents();
  QVERIFY(view_->grab().save(dir + "/dcob-layout-light.png"));
  const QPalette light = QApplication::palette();
  QApplication::setPalette(darkPalette());
  QCoreApplication::processEvents();
  QVERIFY(view_->grab().save(dir + "/dcob-layout-dark.png"));
  QApplication::setPalette(light);
  view_->exportImage(dir + "/dcob-export.png");
  auto compose = [&](QWidget* popup, const QString& name) {
    QImage shot = view_->grab().toImage();
    QPainter p(&shot);
    p.drawPixmap(view_->mapFromGlobal(popup->mapToGlobal(QPoint(0, 0))), popup->grab());
    p.end();
    shot.save(dir + "/" + name);
  };
  for (auto [where, name] : std::vector<std::pair<QPoint, QString>>{
           {viewPos(scene_->itemsBoundingRect().bottomRight() + QPointF(-20, 40)), "menu-canvas.png"},
           {viewPos(scene_->nodeRect("learner").center()), "menu-node.png"},
           {portPos("maze.state"), "menu-port.png"}}) {
    QMenu* menu = openMenuAt(where);
    QVERIFY(menu);
    QTest::qWait(30);
    compose(menu, name);
    menu->close();
  }
  drag(portPos("maze.reward"), viewPos(scene_->itemsBoundingRect().bottomRight() + QPointF(-150, 60)));
  QVERIFY(view_->quickAdd());
  QTest::qWait(30);
  compose(view_->quickAdd(), "quick-add-from-link.png");
  view_->quickAdd()->close();
  view_->setPresentationScale(1.5);
  view_->fitAll();
  QCoreApplication::processEvents();
  view_->grab().save(dir + "/dcob-presentation.png");
}

}  // namespace skygraph::app

QTEST_MAIN(skygraph::app::CanvasFeaturesTest)
#include "canvas_features_test.moc"
