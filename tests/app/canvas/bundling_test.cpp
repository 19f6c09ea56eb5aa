// Link bundling on the canvas (View > Bundle Links): links that leave one node and go the same
// way share a trunk, each kind its own, and every link stays pickable at its own ends, follows
// its nodes, and fades or hides with the event links.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QHelpEvent>
#include <QLineF>
#include <QTest>
#include <QToolTip>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/link_item.h"
#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"
#include "nodes/register_all.h"
#include "tests/support/canvas_fixture.h"

namespace skygraph::app {

class BundlingTest : public test::CanvasFixture {
  Q_OBJECT

 private slots:
  void initTestCase() { registerAllNodes(registry_); }
  void init() { QVERIFY(openCanvas()); }
  void cleanup() { closeCanvas(); }

  void theViewMenuTurnsBundlingOnAndOff();
  void linksBetweenTwoNodesShareTheirMiddle();
  void aFanFromOnePortSharesItsHub();
  void linksGoingOppositeWaysStayApart();
  void eachLinkStaysPickableAtItsOwnEnd();
  void movingANodeMovesTheBundle();
  void dataAndEventLinksDoNotMerge();
  void bundlingWorksWithFadedAndHiddenEventLinks();
  void backwardLinksKeepTheirLoop();
  void screenshots();

 private:
  QAction* viewAction(const QString& name) const;
  // The humanoid's robot and task side by side: three data links and one event between them.
  void robotAndTask(const QPointF& task_at = {500, 120});
  LinkItem* item(const QString& from, const QString& to) const;
  // The point of the path halfway across between its ends: links whose ends are in the same
  // two port columns are compared at the same x.
  static QPointF middle(const LinkItem* l);
  // The point of its path nearest to the vertical at `x`.
  static QPointF pointAtX(const LinkItem* l, qreal x);
  static qreal apart(const QPointF& a, const QPointF& b) { return QLineF(a, b).length(); }
};

QPointF BundlingTest::middle(const LinkItem* l) {
  const QPainterPath& p = l->path();
  return pointAtX(l, (p.pointAtPercent(0).x() + p.pointAtPercent(1).x()) / 2);
}

QPointF BundlingTest::pointAtX(const LinkItem* l, qreal x) {
  const QPainterPath& p = l->path();
  QPointF best = p.pointAtPercent(0);
  for (int i = 0; i <= 1000; ++i)
    if (const QPointF s = p.pointAtPercent(i / 1000.0); std::abs(s.x() - x) < std::abs(best.x() - x))
      best = s;
  return best;
}

QAction* BundlingTest::viewAction(const QString& name) const {
  for (QAction* a : view_->viewActions())
    if (a->objectName() == name) return a;
  return nullptr;
}

void BundlingTest::robotAndTask(const QPointF& task_at) {
  addNode("robot", "Humanoid", {0, 0});
  addNode("task", "HumanoidTask", task_at);
  link("robot.state", "task.state");
  link("robot.body_contact", "task.body_contact");
  link("robot.head_contact", "task.head_contact");
  link("robot.end", "task.sim_end");
  scene_->rerouteLinks();
}

LinkItem* BundlingTest::item(const QString& from, const QString& to) const {
  LinkItem* l = scene_->linkItem({from, to});
  if (!l) qFatal("no link %s -> %s", qPrintable(from), qPrintable(to));
  return l;
}

void BundlingTest::theViewMenuTurnsBundlingOnAndOff() {
  QAction* bundle = viewAction("bundleLinks");
  QVERIFY(bundle && bundle->isCheckable() && !bundle->isChecked());
  QVERIFY(!scene_->bundlesLinks());
  bundle->trigger();
  QVERIFY(bundle->isChecked() && scene_->bundlesLinks());
  bundle->trigger();
  QVERIFY(!scene_->bundlesLinks());
}

void BundlingTest::linksBetweenTwoNodesShareTheirMiddle() {
  robotAndTask();
  LinkItem* state = item("robot.state", "task.state");
  LinkItem* head = item("robot.head_contact", "task.head_contact");
  // Apart without bundling: each curve runs between its own two ports.
  QVERIFY2(apart(middle(state), middle(head)) > 15, "the ports are rows apart");
  viewAction("bundleLinks")->trigger();
  QVERIFY(state->bundle() && head->bundle());
  QVERIFY2(apart(middle(state), middle(head)) < 3, "one trunk");
  // Still from port to port.
  QCOMPARE(state->path().pointAtPercent(0), scene_->portItem("robot.state")->anchor());
  QCOMPARE(state->path().pointAtPercent(1), scene_->portItem("task.state")->anchor());
  QCOMPARE(head->path().pointAtPercent(1), scene_->portItem("task.head_contact")->anchor());
  viewAction("bundleLinks")->trigger();
  QVERIFY(!state->bundle());
  QVERIFY(apart(middle(state), middle(head)) > 15);
}

void BundlingTest::aFanFromOnePortSharesItsHub() {
  // The loop's control step to three nodes stacked far to its right, as in a learning graph.
  addNode("loop", "EpisodeLoop", {0, 250});
  addNode("robot", "Humanoid", {1000, 0});
  addNode("task", "HumanoidTask", {1000, 300});
  addNode("act", "DCOB", {1000, 600});
  link("loop.control_step", "robot.control_step");
  link("loop.control_step", "task.control_step");
  link("loop.control_step", "act.control_step");
  scene_->rerouteLinks();
  LinkItem* to_robot = item("loop.control_step", "robot.control_step");
  LinkItem* to_act = item("loop.control_step", "act.control_step");
  // How far apart the outermost two are this far to the right of the loop's port.
  auto spread = [&](qreal along) {
    const qreal x = scene_->portItem("loop.control_step")->anchor().x() + along;
    auto at = [x](const LinkItem* l) {
      for (int i = 0; i <= 1000; ++i)
        if (const QPointF p = l->path().pointAtPercent(i / 1000.0); p.x() >= x) return p.y();
      return 1e9;
    };
    return std::abs(at(to_robot) - at(to_act));
  };
  const qreal plain = spread(250);
  viewAction("bundleLinks")->trigger();
  // One course out of the loop, then apart to the ends.
  QVERIFY2(spread(250) < plain / 3, qPrintable(QString("%1 vs %2").arg(spread(250)).arg(plain)));
  QVERIFY(spread(700) > 250);
}

void BundlingTest::linksGoingOppositeWaysStayApart() {
  addNode("robot", "Humanoid", {0, 300});
  addNode("up", "HumanoidTask", {500, -400});
  addNode("down", "HumanoidTask", {500, 1000});
  link("robot.state", "up.state");
  link("robot.state", "down.state");
  viewAction("bundleLinks")->trigger();
  // Far apart in direction, so not one trunk: each keeps nearly its own course.
  const LinkItem* up = item("robot.state", "up.state");
  const LinkItem* down = item("robot.state", "down.state");
  QVERIFY(up->bundle() && down->bundle());
  const qreal own_y = scene_->portItem("robot.state")->anchor().y();
  QVERIFY(std::abs(up->bundle()->source_trunk.y() - own_y) > 150);
  QVERIFY(up->bundle()->source_trunk.y() < own_y && down->bundle()->source_trunk.y() > own_y);
}

void BundlingTest::eachLinkStaysPickableAtItsOwnEnd() {
  robotAndTask();
  viewAction("bundleLinks")->trigger();
  view_->fitAll();
  for (const auto& [from, to] : std::vector<std::pair<QString, QString>>{
           {"robot.state", "task.state"},
           {"robot.body_contact", "task.body_contact"},
           {"robot.head_contact", "task.head_contact"}}) {
    LinkItem* l = item(from, to);
    // On its own path, just clear of each port's mark.
    const QPointF near_end = pointAtX(l, scene_->portItem(to)->anchor().x() - 14);
    QCOMPARE(scene_->itemAt(near_end, view_->transform()), static_cast<QGraphicsItem*>(l));
    const QPointF near_start = pointAtX(l, scene_->portItem(from)->anchor().x() + 14);
    QCOMPARE(scene_->itemAt(near_start, view_->transform()), static_cast<QGraphicsItem*>(l));
    // A click there selects that link alone.
    QTest::mouseClick(view_->viewport(), Qt::LeftButton, {}, viewPos(near_end));
    QCOMPARE(scene_->selectedLinks().size(), size_t(1));
    QCOMPARE(scene_->selectedLinks().front(), (DocLink{from, to}));
    // And hovering there tells which link it is.
    QHelpEvent help(QEvent::ToolTip, viewPos(near_end),
                    view_->viewport()->mapToGlobal(viewPos(near_end)));
    QApplication::sendEvent(view_->viewport(), &help);
    QTRY_VERIFY(QToolTip::isVisible());
    QVERIFY2(QToolTip::text().contains(to), qPrintable(QToolTip::text()));
    QToolTip::hideText();
  }
}

void BundlingTest::movingANodeMovesTheBundle() {
  robotAndTask();
  viewAction("bundleLinks")->trigger();
  view_->fitAll();
  LinkItem* state = item("robot.state", "task.state");
  LinkItem* body = item("robot.body_contact", "task.body_contact");
  const QPointF before = middle(state);
  // Dragged by its title, as a user moves it.
  const QPointF title = scene_->nodeRect("task").topLeft() + QPointF(30, 10);
  drag(viewPos(title), viewPos(title + QPointF(0, 240)));
  QVERIFY(doc_->node("task")->pos.y() > 300);
  // Its ends at once, the bundle once the event loop turns.
  QTRY_VERIFY2(middle(state).y() - before.y() > 80, "the trunk followed the node");
  QVERIFY(apart(middle(state), middle(body)) < 3);
  QCOMPARE(state->path().pointAtPercent(1), scene_->portItem("task.state")->anchor());
  // Undo puts it back, and the bundle with it.
  undo_->undo();
  QTRY_VERIFY(apart(middle(state), before) < 1);
}

void BundlingTest::dataAndEventLinksDoNotMerge() {
  robotAndTask();
  viewAction("bundleLinks")->trigger();
  LinkItem* state = item("robot.state", "task.state");
  LinkItem* end = item("robot.end", "task.sim_end");
  QVERIFY(state->bundle() && end->bundle());
  // The event is alone of its kind between the two, so its hubs are its own ports' rows.
  QCOMPARE(end->bundle()->source_hub.y(), scene_->portItem("robot.end")->anchor().y());
  QCOMPARE(end->bundle()->target_hub.y(), scene_->portItem("task.sim_end")->anchor().y());
  QVERIFY(std::abs(end->bundle()->source_hub.y() - state->bundle()->source_hub.y()) > 15);
  // More events the same way change the events' bundle, never the data's.
  const BundleRoute data = *state->bundle();
  const BundleRoute event = *end->bundle();
  addNode("loop", "EpisodeLoop", {900, 300});
  link("robot.end", "loop.end_episode");
  link("task.end", "loop.end_episode");
  scene_->rerouteLinks();
  QCOMPARE(*state->bundle(), data);
  QVERIFY(!(*end->bundle() == event));
}

void BundlingTest::bundlingWorksWithFadedAndHiddenEventLinks() {
  robotAndTask();
  addNode("loop", "EpisodeLoop", {-400, 0});
  link("loop.control_step", "robot.control_step");
  link("loop.control_step", "task.control_step");
  scene_->rerouteLinks();
  LinkItem* state = item("robot.state", "task.state");
  LinkItem* head = item("robot.head_contact", "task.head_contact");
  LinkItem* step = item("loop.control_step", "task.control_step");
  viewAction("bundleLinks")->trigger();
  viewAction("fadeEventLinks")->trigger();
  QVERIFY(step->isFaded() && step->isVisible() && step->bundle());
  QVERIFY(!state->isFaded() && apart(middle(state), middle(head)) < 3);
  viewAction("hideEventLinks")->trigger();
  QVERIFY(!step->isVisible() && state->isVisible());
  QVERIFY(apart(middle(state), middle(head)) < 3);
  // Nodes moved while the events are hidden: shown again, they are bundled where things are.
  undo_->push(new MoveNodesCommand(doc_.get(), {"task"}, {QPointF(500, 120)}, {QPointF(500, 420)}));
  QTRY_COMPARE(step->path().pointAtPercent(1), scene_->portItem("task.control_step")->anchor());
  viewAction("showEventLinks")->trigger();
  QVERIFY(step->isVisible() && !step->isFaded() && step->bundle());
}

void BundlingTest::backwardLinksKeepTheirLoop() {
  addNode("robot", "Humanoid", {600, 0});
  addNode("task", "HumanoidTask", {0, 0});
  link("robot.state", "task.state");
  link("robot.head_contact", "task.head_contact");
  scene_->rerouteLinks();
  LinkItem* state = item("robot.state", "task.state");
  LinkItem* head = item("robot.head_contact", "task.head_contact");
  const qreal under = std::max(scene_->nodeRect("robot").bottom(), scene_->nodeRect("task").bottom());
  auto depth = [](const LinkItem* l) { return l->path().boundingRect().bottom(); };
  QVERIFY(depth(state) > under && depth(head) > under);
  QVERIFY2(std::abs(depth(state) - depth(head)) > 1, "each row at its own depth");
  viewAction("bundleLinks")->trigger();
  // Still round under both nodes, from port to port, now at one depth.
  QVERIFY(!state->bundle());
  QVERIFY(depth(state) > under);
  QCOMPARE(depth(state), depth(head));
  QCOMPARE(state->path().pointAtPercent(1), scene_->portItem("task.state")->anchor());
  viewAction("bundleLinks")->trigger();
  QVERIFY(std::abs(depth(state) - depth(head)) > 1);
}

void BundlingTest::screenshots() {
  // Saved for a person to look at; README's figures are picked from them.
  const QString dir = "/tmp/canvas_shots";
  QDir().mkpath(dir);
  view_->resize(1400, 700);
  for (const auto& [graph, name] : std::vector<std::pair<QString, QString>>{
           {"humanoid/crawl/3dof_grid_dcob.json", "canvas"}, {"maze2d/dcob.json", "canvas_dcob"}}) {
    const QString error = doc_->load(QStringLiteral(SKYGRAPH_SOURCE_DIR "/graphs/") + graph);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    if (name == "canvas_dcob") scene_->autoLayout();
    QCoreApplication::processEvents();
    view_->fitAll();
    scene_->setLinkBundling(false);
    QCoreApplication::processEvents();
    QVERIFY(view_->grab().save(dir + "/" + name + "_unbundled.png"));
    viewAction("bundleLinks")->trigger();
    QCoreApplication::processEvents();
    QVERIFY(view_->grab().save(dir + "/" + name + "_bundled.png"));
    viewAction("bundleLinks")->trigger();
  }
}

}  // namespace skygraph::app

QTEST_MAIN(skygraph::app::BundlingTest)
#include "bundling_test.moc"
