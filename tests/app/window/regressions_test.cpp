// Bugs a teacher or a researcher met in the window, each driven as they met it.
#include <qcustomplot.h>

#include <QAction>
#include <QDirIterator>
#include <QFile>
#include <QInputDialog>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"
#include "app/inspector/inspector.h"
#include "app/maze/maze_view.h"
#include "app/plots/learning_curve.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

QAction* actionNamed(QWidget* w, const QString& text) {
  for (QAction* a : w->findChildren<QAction*>())
    if (a->text().remove('&') == text) return a;
  return nullptr;
}

QString readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

}  // namespace

class RegressionsTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  std::unique_ptr<MainWindow> w_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    registerAllNodes(registry_);
  }
  void init() {
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
  }
  void cleanup() { w_.reset(); }

  // Ctrl+G with two nodes selected rebuilt the canvas while the selection was read from items
  // already deleted.
  void groupingTwoSelectedNodesWithTheKey() {
    QVERIFY(w_->openFile(source("graphs/tutorial/maze2d_radial.json")));
    w_->scene()->nodeItem("q")->setSelected(true);
    w_->scene()->nodeItem("learner")->setSelected(true);
    QTimer::singleShot(0, this, [] {
      auto* d = qobject_cast<QInputDialog*>(QApplication::activeModalWidget());
      QVERIFY(d);
      d->setTextValue("Learner");
      d->accept();
    });
    w_->view()->setFocus();
    QTest::keyClick(w_->view()->viewport(), Qt::Key_G, Qt::ControlModifier);
    QVERIFY(w_->document()->node("q") == nullptr);
    QVERIFY(w_->document()->compositeNames().contains("Learner"));
    QVERIFY(w_->scene()->selectedNodeIds().size() <= 1);
    w_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w_.get()));
    QTest::keyClick(w_->view()->viewport(), Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(w_->document()->node("q") != nullptr);
  }

  void selectAllThenOpenAnotherGraph() {
    QVERIFY(w_->openFile(source("graphs/maze2d/dcob.json")));
    w_->view()->setFocus();
    QTest::keyClick(w_->view()->viewport(), Qt::Key_A, Qt::ControlModifier);
    QVERIFY(w_->scene()->selectedNodeIds().size() > 2);
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QVERIFY(w_->scene()->selectedNodeIds().isEmpty());
    QCOMPARE(w_->inspector()->shownNode(), QString());
  }

  // Problems named the previous file, with the lines of the app's own serialization.
  void problemsNameTheFileOnDiskAndItsLines() {
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        "{\n  \"skygraph\": 1,\n  \"nodes\": [\n    {\"id\": \"loop\", \"type\": "
        "\"EpisodeLoop\"},\n"
        "    {\"id\": \"x\", \"type\": \"NoSuchType\"}\n  ],\n  \"links\": []\n}\n");
    f.close();
    QVERIFY(w_->openFile(source("graphs/maze2d/dcob.json")));
    QVERIFY(w_->openFile(bad));
    QStringList texts;
    for (int i = 0; i < w_->problemsList()->count(); ++i)
      texts << w_->problemsList()->item(i)->text();
    const QString all = texts.join('\n');
    QVERIFY2(all.contains(bad + ":5:"), qPrintable(all));
    QVERIFY(!all.contains("dcob.json"));
    // A new graph is "untitled", with no lines.
    w_->document()->clear();
    w_->document()->insertNode({"x", "NoSuchType", Json::object(), {}});
    texts.clear();
    for (int i = 0; i < w_->problemsList()->count(); ++i)
      texts << w_->problemsList()->item(i)->text();
    QVERIFY(texts.join('\n').contains("untitled: "));
    QVERIFY(!texts.join('\n').contains("untitled:1"));
  }

  // A malformed file left the old graph and title with another file's message.
  void aMalformedFileIsRefusedWholeAndTheOpenGraphStays() {
    QTemporaryDir dir;
    const QString bad = dir.filePath("broken.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"skygraph\": 1, \"nodes\": [");
    f.close();
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    const QString title = w_->windowTitle();
    const int nodes = static_cast<int>(w_->document()->nodes().size());
    const int problems = w_->problemsList()->count();
    QVERIFY(!w_->openFile(bad));
    QVERIFY(w_->lastError().contains("broken.json:1:"));
    QCOMPARE(w_->windowTitle(), title);
    QCOMPARE(static_cast<int>(w_->document()->nodes().size()), nodes);
    QCOMPARE(w_->problemsList()->count(), problems);
    QVERIFY(w_->document()->path().endsWith("chain_walk.json"));
  }

  // The Episodes box ignored the graph's run section, and kept what was typed for the last file.
  void episodesFollowTheGraphsRunSection() {
    auto* box = w_->findChild<QSpinBox*>("episodes");
    QVERIFY(box);
    QVERIFY(w_->openFile(source("graphs/tutorial/maze2d_radial.json")));
    QCOMPARE(box->value(), 500);
    box->setValue(77);
    QVERIFY(w_->openFile(source("graphs/maze2d/dcob.json")));
    const Json run = w_->document()->toJson().value("run", Json::object());
    QCOMPARE(box->value(), run.contains("episodes") ? run["episodes"].get<int>() : 1000);
  }

  // The maze view kept the last run's frame after Open, and a graph without a maze showed one.
  void viewsClearWhenTheGraphChanges() {
    QVERIFY(w_->openFile(source("graphs/maze2d/dcob.json")));
    QVERIFY(w_->startRun(3));
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QTRY_VERIFY(w_->mazeView()->snapshot().valid);
    QVERIFY(w_->plot()->runCount() > 0);
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QTest::qWait(200);  // whatever the last run still had queued arrives, and must be dropped
    QVERIFY(!w_->mazeView()->snapshot().valid);
    QCOMPARE(w_->plot()->runCount() == 0 || w_->plot()->pointCount(0) == 0, true);
  }

  // Before a run, S and G overlapped at the origin: the open graph's maze shows as it is.
  void aMazeShowsBeforeTheFirstRun() {
    QVERIFY(w_->openFile(source("graphs/maze2d/dcob.json")));
    QTRY_VERIFY(w_->mazeView()->snapshot().valid);
    const auto& s = w_->mazeView()->snapshot();
    QVERIFY(s.start != s.goal);
    QVERIFY(!s.walls.empty());
  }

  void stopIsDisabledOnceARunEnds() {
    auto* stop = w_->findChild<QAction*>("stop");
    QVERIFY(stop);
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QVERIFY(!stop->isEnabled());
    QVERIFY(w_->startRun(5));
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QTRY_VERIFY(!stop->isEnabled());
  }

  void editActionsNeedASelection() {
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QAction* cut = actionNamed(w_.get(), "Cut");
    QAction* copy = actionNamed(w_.get(), "Copy");
    QAction* del = actionNamed(w_.get(), "Delete");
    QVERIFY(cut && copy && del);
    w_->scene()->clearSelection();
    QVERIFY(!cut->isEnabled() && !copy->isEnabled() && !del->isEnabled());
    w_->scene()->nodeItem(w_->document()->nodes().front().id)->setSelected(true);
    QVERIFY(cut->isEnabled() && copy->isEnabled() && del->isEnabled());
  }

  void resetThenRunKeepsCurveLabelsApart() {
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QVERIFY(w_->startRun(3));
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QTRY_COMPARE(w_->plot()->pointCount(0), 3);
    auto* reset = w_->findChild<QAction*>("reset");
    auto* run = w_->findChild<QAction*>("run");
    reset->trigger();
    run->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QSet<QString> names;
    for (int i = 0; i < w_->plot()->runCount(); ++i) names.insert(w_->plot()->runName(i));
    QCOMPARE(names.size(), w_->plot()->runCount());
    QCOMPARE(w_->plot()->runCount(), 2);
  }

  // The window was resized to 1600x1000 after its geometry was restored: on a small screen the
  // status bar, where refusals appear, was off-screen.
  void theWindowFitsAProjector() {
    for (const QSize size : {QSize(1280, 720), QSize(1366, 768)}) {
      w_->resize(size);
      QCoreApplication::processEvents();
      QVERIFY2(w_->minimumSizeHint().width() <= 1280 && w_->minimumSizeHint().height() <= 720,
               qPrintable(QString("minimum %1x%2")
                              .arg(w_->minimumSizeHint().width())
                              .arg(w_->minimumSizeHint().height())));
      QCOMPARE(w_->size(), size);
      QVERIFY(w_->statusBar()->geometry().bottom() <= w_->height());
      QVERIFY2(w_->view()->width() >= 300, qPrintable(QString::number(w_->view()->width())));
    }
  }

  // One point gave an x axis of -400..400 and the same y label twice; three showed episode 0.5.
  void aFewPointsHaveSaneAxes() {
    LearningCurvePlot plot;
    plot.resize(600, 400);
    const int run = plot.addRun("seed 1");
    plot.appendEpisode(run, 0, 100, 0.1, -40.909);
    plot.flush();
    QCPRange x = plot.customPlot()->xAxis->range();
    QVERIFY2(x.lower >= -1 && x.upper >= 9 && x.upper <= 20,
             qPrintable(QString("%1..%2").arg(x.lower).arg(x.upper)));
    QCPRange y = plot.customPlot()->yAxis->range();
    QVERIFY(y.size() > 0.5);
    QVERIFY(y.contains(-40.909));
    plot.appendEpisode(run, 1, 100, 0.2, -30);
    plot.appendEpisode(run, 2, 100, 0.3, -20);
    plot.flush();
    plot.customPlot()->replot();
    for (double tick : plot.customPlot()->xAxis->tickVector()) QCOMPARE(tick, std::round(tick));
  }

  void saveAsAddsTheSuffixAndHasItsKey() {
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QTemporaryDir dir;
    QVERIFY(w_->saveTo(dir.filePath("mine")));
    QVERIFY(QFile::exists(dir.filePath("mine.json")));
    QCOMPARE(w_->document()->path(), dir.filePath("mine.json"));
    QAction* save_as = actionNamed(w_.get(), "Save As...");
    QVERIFY(save_as);
    QVERIFY(save_as->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)));
  }

  // "Ready to run" was said of a learner no reward reached; now Problems names the port.
  void readyToRunSaysWhatIsMissing() {
    QVERIFY(w_->openFile(source("graphs/tutorial/maze2d_radial.json")));
    QCOMPARE(w_->problemsList()->item(0)->text(),
             QString("No problems: the graph is ready to run."));
    DocLink reward;
    for (const DocLink& l : w_->document()->links())
      if (l.to == "learner.reward") reward = l;
    QVERIFY(!reward.from.isEmpty());
    w_->document()->removeLink(reward);
    QStringList texts;
    for (int i = 0; i < w_->problemsList()->count(); ++i)
      texts << w_->problemsList()->item(i)->text();
    QVERIFY2(texts.join('\n').contains("node 'learner' (QLambda): slot 'reward' is not linked"),
             qPrintable(texts.join('\n')));
    // Every shipped graph is ready as shipped.
    GraphDocument doc(registry_);
    QDirIterator it(source("graphs"), {"*.json"}, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
      const QString f = it.next();
      if (f.contains("/bfs/")) continue;
      QVERIFY(doc.load(f).isEmpty());
      const Problems p = doc.readiness();
      QVERIFY2(p.empty(),
               qPrintable(f + ": " + QString::fromStdString(p.empty() ? "" : p.front().message)));
    }
  }

  // Saving reordered every key; now a moved node changes its two coordinates and nothing else.
  void saveKeepsTheFilesOrderAndFormatting() {
    QTemporaryDir dir;
    const QString copy = dir.filePath("radial.json");
    QVERIFY(QFile::copy(source("graphs/tutorial/maze2d_radial.json"), copy));
    QVERIFY(w_->openFile(copy));
    QVERIFY(w_->saveTo(copy));
    const QStringList before = readAll(copy).split('\n');
    w_->document()->moveNode("maze", w_->document()->node("maze")->pos + QPointF(40, 10));
    QVERIFY(w_->saveTo(copy));
    const QStringList after = readAll(copy).split('\n');
    QCOMPARE(after.size(), before.size());
    int changed = 0;
    for (int i = 0; i < before.size(); ++i) changed += before[i] != after[i];
    QCOMPARE(changed, 2);
    // The keys of the original stay in their order.
    const QString text = readAll(copy);
    QVERIFY(text.indexOf("\"skygraph\"") < text.indexOf("\"name\""));
    QVERIFY(text.indexOf("\"name\"") < text.indexOf("\"description\""));
    QVERIFY(text.indexOf("\"nodes\"") < text.indexOf("\"links\""));
  }
};

QTEST_MAIN(RegressionsTest)
#include "regressions_test.moc"
