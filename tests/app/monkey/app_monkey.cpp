// app_monkey: thousands of random document actions through the real window, replayable by seed.
//   app_monkey --seed S --steps N [--graph FILE] [--verbose]
// Each step is one thing a user does (add, delete, link, unlink, move, type a parameter and
// commit it one of five ways, group, ungroup, open a composite and go back, undo, redo, open
// another graph, run a few episodes, stop), mostly as key and mouse events into the widgets.
// After each step the document must be valid and the views must agree with it. Exit 0 when
// every step held; otherwise 1, with the seed, the step and the action that broke.
#include <QAbstractSpinBox>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QCommandLineParser>
#include <QGraphicsItem>
#include <QLineEdit>
#include <QSet>
#include <QStandardPaths>
#include <QTest>
#include <QUndoStack>
#include <cstdio>
#include <functional>
#include <random>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/link_item.h"
#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"
#include "app/inspector/inspector.h"
#include "app/window/composite_editor.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/shipped_graphs.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

class Monkey {
 public:
  Monkey(MainWindow& w, std::uint64_t seed, QStringList graphs, bool verbose)
      : w_(w), rng_(seed), graphs_(std::move(graphs)), verbose_(verbose) {}

  // The name of the action of the step, for the report.
  QString step();
  // Empty when the document and the views agree; else what is wrong.
  QString check() const;

 private:
  int pick(int n) { return n <= 0 ? 0 : std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  QString randomId() {
    const auto& nodes = w_.document()->nodes();
    return nodes.empty() ? QString()
                         : nodes[static_cast<size_t>(pick(static_cast<int>(nodes.size())))].id;
  }
  void settle() {
    QCoreApplication::processEvents();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    QCoreApplication::processEvents();
  }
  QWidget* canvas() const { return w_.view()->viewport(); }
  void key(QWidget* target, Qt::Key k, Qt::KeyboardModifiers m = Qt::NoModifier) {
    QTest::keyClick(target, k, m);
  }
  void selectOnly(const QStringList& ids) {
    w_.scene()->clearSelection();
    for (const QString& id : ids)
      if (NodeItem* item = w_.scene()->nodeItem(id)) item->setSelected(true);
    settle();
  }
  QPoint viewPos(const QPointF& scene_pos) const { return w_.view()->mapFromScene(scene_pos); }

  QString addNode();
  QString deleteNodes();
  QString linkPorts();
  QString unlink();
  QString moveNode();
  QString editParameter();
  QString group();
  QString ungroup();
  QString compositeRoundTrip();
  QString openGraph();
  QString runEpisodes();

  MainWindow& w_;
  std::mt19937_64 rng_;
  QStringList graphs_;
  bool verbose_;
  int groups_made_ = 0;
};

QString Monkey::addNode() {
  QStringList types;
  for (const NodeType& t : w_.document()->registry().all())
    types << QString::fromStdString(t.info.name);
  types << w_.document()->compositeNames();
  const QString type = types[pick(static_cast<int>(types.size()))];
  w_.view()->addNodeAtCenter(type);
  return "add " + type;
}

QString Monkey::deleteNodes() {
  QStringList ids;
  for (int k = 1 + pick(3); k > 0; --k)
    if (QString id = randomId(); !id.isEmpty()) ids << id;
  selectOnly(ids);
  w_.view()->setFocus();
  key(canvas(), Qt::Key_Delete);
  return "delete " + ids.join(',');
}

QString Monkey::linkPorts() {
  std::vector<PortItem*> outs, ins;
  for (const DocNode& n : w_.document()->nodes())
    if (NodeItem* item = w_.scene()->nodeItem(n.id))
      for (PortItem* p : item->ports()) (p->isInput() ? ins : outs).push_back(p);
  if (outs.empty() || ins.empty()) return "link (no ports)";
  PortItem* from = outs[static_cast<size_t>(pick(static_cast<int>(outs.size())))];
  PortItem* to = ins[static_cast<size_t>(pick(static_cast<int>(ins.size())))];
  const QString what = "link " + from->label() + " -> " + to->label();
  w_.view()->centerOn(from);
  const QPoint a = viewPos(from->sceneBoundingRect().center());
  QTest::mousePress(canvas(), Qt::LeftButton, Qt::NoModifier, a);
  w_.view()->ensureVisible(to);
  const QPoint b = viewPos(to->sceneBoundingRect().center());
  QTest::mouseMove(canvas(), (a + b) / 2);
  QTest::mouseMove(canvas(), b);
  QTest::mouseRelease(canvas(), Qt::LeftButton, Qt::NoModifier, b);
  return what;
}

QString Monkey::unlink() {
  const auto& links = w_.document()->links();
  if (links.empty()) return "unlink (none)";
  const DocLink l = links[static_cast<size_t>(pick(static_cast<int>(links.size())))];
  w_.scene()->clearSelection();
  if (LinkItem* item = w_.scene()->linkItem(l)) item->setSelected(true);
  settle();
  w_.view()->setFocus();
  key(canvas(), Qt::Key_Delete);
  return "unlink " + l.from + " -> " + l.to;
}

QString Monkey::moveNode() {
  const QString id = randomId();
  NodeItem* item = id.isEmpty() ? nullptr : w_.scene()->nodeItem(id);
  if (!item) return "move (none)";
  w_.view()->centerOn(item);
  const QRectF r = item->sceneBoundingRect();
  const QPoint a = viewPos(QPointF(r.center().x(), r.top() + 8));  // the title bar
  const QPoint b = a + QPoint(pick(200) - 100, pick(200) - 100);
  QTest::mousePress(canvas(), Qt::LeftButton, Qt::NoModifier, a);
  QTest::mouseMove(canvas(), (a + b) / 2);
  QTest::mouseMove(canvas(), b);
  QTest::mouseRelease(canvas(), Qt::LeftButton, Qt::NoModifier, b);
  return "move " + id;
}

QString Monkey::editParameter() {
  const QString id = randomId();
  const DocNode* n = id.isEmpty() ? nullptr : w_.document()->node(id);
  const NodeType* type = n ? w_.document()->nodeType(n->type) : nullptr;
  if (!type || type->params.empty()) return "edit (no parameters)";
  selectOnly({id});
  if (w_.inspector()->shownNode() != id) return "edit (not shown: " + id + ")";
  const ParamSpec& spec =
      type->params[static_cast<size_t>(pick(static_cast<int>(type->params.size())))];
  const QString name = QString::fromStdString(spec.name);
  QWidget* e = w_.inspector()->editor(name);
  if (!e) return "edit (no editor for " + id + "." + name + ")";
  QString what = "edit " + id + "." + name;
  QTest::mouseClick(e, Qt::LeftButton, Qt::NoModifier, QPoint(8, e->height() / 2));
  e->setFocus();
  settle();
  if (auto* c = qobject_cast<QCheckBox*>(e)) {
    key(c, Qt::Key_Space);
    return what + " (toggle)";
  }
  if (auto* c = qobject_cast<QComboBox*>(e)) {
    key(c, chance(0.5) ? Qt::Key_Down : Qt::Key_Up);
    return what + " (choice)";
  }
  static const char* texts[] = {
      "8",         "0",     "-1",         "3.5",           "1e9",
      "abc",       "",      "[0.1, 0.2]", "[[1,2],[3,4]]", "$directions",
      "$max_time", "$nope", "true",       "\"s\"",         "999999999999"};
  const QString text = texts[pick(static_cast<int>(std::size(texts)))];
  if (auto* s = qobject_cast<QAbstractSpinBox*>(e)) {
    const int how = pick(4);
    if (how == 0) {
      key(s, Qt::Key_Up);
      return what + " (arrow)";
    }
    if (how == 1) {
      QWheelEvent wheel(QPointF(5, 5), s->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, 120),
                        Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
      QApplication::sendEvent(s, &wheel);
      return what + " (wheel)";
    }
    s->selectAll();
    QTest::keyClicks(s, text);
    what += " = '" + text + "'";
  } else if (auto* l = qobject_cast<QLineEdit*>(e)) {
    l->selectAll();
    QTest::keyClicks(l, text);
    what += " = '" + text + "'";
  }
  switch (pick(3)) {
    case 0:
      key(e, Qt::Key_Return);
      return what + " (Enter)";
    case 1:
      key(e, Qt::Key_Tab);
      return what + " (Tab)";
    default:
      // Focus goes to the canvas, as when the user clicks there.
      w_.view()->setFocus(Qt::MouseFocusReason);
      return what + " (focus out)";
  }
}

QString Monkey::group() {
  QStringList ids;
  for (int k = 2 + pick(3); k > 0; --k)
    if (QString id = randomId(); !id.isEmpty() && !ids.contains(id)) ids << id;
  selectOnly(ids);
  const QString name = QString("Group%1").arg(++groups_made_);
  const QString err = w_.groupSelection(name);
  return "group " + ids.join(',') + (err.isEmpty() ? "" : " (refused: " + err + ")");
}

QString Monkey::ungroup() {
  for (const DocNode& n : w_.document()->nodes())
    if (w_.document()->compositeDefinition(n.type).is_object() && chance(0.5)) {
      selectOnly({n.id});
      const QString err = w_.ungroupSelection();
      return "ungroup " + n.id + (err.isEmpty() ? "" : " (refused: " + err + ")");
    }
  return "ungroup (none)";
}

QString Monkey::compositeRoundTrip() {
  for (const DocNode& n : w_.document()->nodes()) {
    if (!w_.document()->compositeDefinition(n.type).is_object()) continue;
    const QString err = w_.openComposite(n.id);
    if (!err.isEmpty()) return "open composite " + n.id + " (refused: " + err + ")";
    settle();
    const auto editors = w_.findChildren<CompositeEditor*>();
    if (editors.isEmpty()) return "open composite " + n.id + " (no editor)";
    CompositeEditor* ed = editors.back();
    // One edit inside, then back (applied) or cancelled.
    const auto& inner = ed->document()->nodes();
    if (!inner.empty() && chance(0.5)) {
      const QString id = inner[static_cast<size_t>(pick(static_cast<int>(inner.size())))].id;
      ed->document()->moveNode(id, ed->document()->node(id)->pos + QPointF(40, 0));
    }
    const bool back = chance(0.7);
    if (back) {
      ed->apply();
      ed->accept();
    } else {
      ed->reject();
    }
    return "composite " + n.id + (back ? " and back" : " and cancel");
  }
  return "composite (none)";
}

QString Monkey::openGraph() {
  if (graphs_.isEmpty()) return "open (no graphs)";
  const QString g = graphs_[pick(static_cast<int>(graphs_.size()))];
  w_.openFile(g);
  return "open " + QFileInfo(g).fileName();
}

QString Monkey::runEpisodes() {
  if (!w_.startRun(1 + pick(3))) return "run (refused)";
  QTest::qWait(pick(150));
  if (chance(0.5)) {
    w_.activateWindow();
    key(&w_, Qt::Key_F5, Qt::ShiftModifier);  // Stop
  }
  return "run";
}

QString Monkey::step() {
  // Weights: the edits users make most often come most often.
  static const std::vector<std::pair<int, int>> weights = {
      {0, 10}, {1, 6},  {2, 10}, {3, 5},  {4, 8},  {5, 20}, {6, 3},  {7, 3}, {8, 2},
      {9, 8},  {10, 6}, {11, 2}, {12, 2}, {13, 3}, {14, 2}, {15, 2}, {16, 1}};
  int total = 0;
  for (auto [a, wgt] : weights) total += wgt;
  int r = pick(total), action = 0;
  for (auto [a, wgt] : weights) {
    if (r < wgt) {
      action = a;
      break;
    }
    r -= wgt;
  }
  QString what;
  switch (action) {
    case 0:
      what = addNode();
      break;
    case 1:
      what = deleteNodes();
      break;
    case 2:
      what = linkPorts();
      break;
    case 3:
      what = unlink();
      break;
    case 4:
      what = moveNode();
      break;
    case 5:
      what = editParameter();
      break;
    case 6:
      what = group();
      break;
    case 7:
      what = ungroup();
      break;
    case 8:
      what = compositeRoundTrip();
      break;
    case 9:
      w_.view()->setFocus();
      key(canvas(), Qt::Key_Z, Qt::ControlModifier);
      what = "undo";
      break;
    case 10:
      w_.view()->setFocus();
      key(canvas(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
      what = "redo";
      break;
    case 11:
      what = openGraph();
      break;
    case 12:
      what = runEpisodes();
      break;
    case 13:
      w_.view()->setFocus();
      key(canvas(), Qt::Key_A, Qt::ControlModifier);
      what = "select all";
      if (chance(0.3)) {
        key(canvas(), Qt::Key_G, Qt::ControlModifier | Qt::ShiftModifier);
        what += ", ungroup key";
      }
      break;
    case 14:
      w_.view()->setFocus();
      key(canvas(), Qt::Key_D, Qt::ControlModifier);
      what = "duplicate";
      break;
    case 15:
      w_.view()->setFocus();
      key(canvas(), Qt::Key_C, Qt::ControlModifier);
      key(canvas(), Qt::Key_V, Qt::ControlModifier);
      what = "copy, paste";
      break;
    case 16:
      w_.runner()->stop();
      what = "stop";
      break;
  }
  settle();
  if (verbose_) std::fprintf(stderr, "  %s\n", qPrintable(what));
  return what;
}

QString Monkey::check() const {
  const GraphDocument* doc = w_.document();
  QSet<QString> ids;
  for (const DocNode& n : doc->nodes()) {
    if (ids.contains(n.id)) return "two nodes are called '" + n.id + "'";
    ids.insert(n.id);
    if (!w_.scene()->nodeItem(n.id)) return "node '" + n.id + "' has no item on the canvas";
    if (doc->node(n.id) != &n) return "the id index does not find node '" + n.id + "'";
  }
  int node_items = 0, link_items = 0;
  for (QGraphicsItem* item : w_.scene()->items()) {
    node_items += item->type() == NodeItem::Type;
    link_items += item->type() == LinkItem::Type;
  }
  if (node_items != static_cast<int>(doc->nodes().size()))
    return QString("%1 node items for %2 nodes").arg(node_items).arg(doc->nodes().size());
  for (const DocLink& l : doc->links()) {
    if (!ids.contains(l.from.section('.', 0, -2)) || !ids.contains(l.to.section('.', 0, -2)))
      return "link " + l.from + " -> " + l.to + " names a node the graph does not have";
    if (!w_.scene()->linkItem(l)) return "link " + l.from + " -> " + l.to + " is not drawn";
  }
  if (link_items != static_cast<int>(doc->links().size()))
    return QString("%1 link items for %2 links").arg(link_items).arg(doc->links().size());
  const QString shown = w_.inspector()->shownNode();
  if (!shown.isEmpty() && !doc->node(shown))
    return "the inspector shows node '" + shown + "', which is gone";
  // What would be saved reads back as the same graph.
  GraphDocument copy(doc->registry());
  const Json saved = doc->toJson();
  copy.fromJson(saved);
  if (copy.toJson() != saved) return "the graph does not read back as it was saved";
  const QUndoStack* undo = w_.undoStack();
  if (undo->index() < 0 || undo->index() > undo->count()) return "the undo stack is out of range";
  return {};
}

QStringList shippedGraphs() {
  QStringList out;
  for (const auto& f : test::shippedGraphFiles()) out << QString::fromStdString(f.string());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  // The offscreen platform says what it cannot do (grab the keyboard, raise a window) at every
  // dock and popup; the report must stay readable.
  qInstallMessageHandler([](QtMsgType type, const QMessageLogContext&, const QString& msg) {
    if (msg.startsWith("This plugin does not support")) return;
    std::fprintf(stderr, "%s\n", qPrintable(msg));
    if (type == QtFatalMsg) std::abort();
  });
  QApplication app(argc, argv);
  QApplication::setApplicationName("SkyGraphMonkey");
  QStandardPaths::setTestModeEnabled(true);  // never the user's settings or recovery file
  QCommandLineParser cli;
  cli.setApplicationDescription("Random document actions through the SkyGraph window, by seed.");
  cli.addHelpOption();
  QCommandLineOption seed_opt("seed", "The seed that picks the actions.", "S", "1");
  QCommandLineOption steps_opt("steps", "How many actions.", "N", "1000");
  QCommandLineOption graph_opt("graph", "Start from (and reopen) this graph only.", "FILE");
  QCommandLineOption verbose_opt("verbose", "Print each action.");
  cli.addOptions({seed_opt, steps_opt, graph_opt, verbose_opt});
  cli.process(app);
  bool ok_seed = false, ok_steps = false;
  const qulonglong seed = cli.value(seed_opt).toULongLong(&ok_seed);
  const long steps = cli.value(steps_opt).toLong(&ok_steps);
  if (!ok_seed || !ok_steps || steps < 0) {
    std::fprintf(stderr, "app_monkey: --seed and --steps take whole numbers >= 0\n");
    return 2;
  }
  QStringList graphs = cli.isSet(graph_opt) ? QStringList{cli.value(graph_opt)} : shippedGraphs();

  NodeRegistry registry;
  registerAllNodes(registry);
  MainWindow w(registry, {.offer_recovery = false, .restore_settings = false});
  w.resize(1280, 720);
  w.show();
  w.activateWindow();
  if (!QTest::qWaitForWindowExposed(&w)) {
    std::fprintf(stderr, "app_monkey: the window did not show\n");
    return 2;
  }
  if (!graphs.isEmpty() && !w.openFile(graphs.front())) {
    std::fprintf(stderr, "app_monkey: cannot open %s: %s\n", qPrintable(graphs.front()),
                 qPrintable(w.lastError()));
    return 2;
  }

  Monkey monkey(w, seed, graphs, cli.isSet(verbose_opt));
  for (long k = 0; k < steps; ++k) {
    if (k > 0 && k % 500 == 0) std::fprintf(stderr, "app_monkey: seed %llu, %ld steps held\n", seed, k);
    const QString what = monkey.step();
    if (const QString wrong = monkey.check(); !wrong.isEmpty()) {
      std::fprintf(stderr, "app_monkey: seed %llu, step %ld, action '%s': %s\n", seed, k,
                   qPrintable(what), qPrintable(wrong));
      std::fprintf(stderr, "replay: app_monkey --seed %llu --steps %ld --verbose\n", seed, k + 1);
      return 1;
    }
  }
  w.runner()->stop();
  std::printf("app_monkey: seed %llu, %ld steps, every step held\n", seed, steps);
  return 0;
}
