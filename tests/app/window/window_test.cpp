// The whole window, as a user drives it: open, run, watch, recover, take screenshots.
#include <QFile>
#include <QImage>
#include <QProcess>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <cmath>
#include <tuple>
#include <qcustomplot.h>

#include "app/document/commands.h"
#include "engine/core/graph.h"
#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"
#include "app/canvas/palette.h"
#include "app/canvas/port_item.h"
#include "app/inspector/inspector.h"
#include "app/maze/maze_view.h"
#include "app/plots/learning_curve.h"
#include "app/plots/probe_plot.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "sims/maze2d/maze2d_world.h"
#include "tests/support/app_window.h"
#include "tests/support/run_helpers.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

// Not blank: several distinct colors over the picture.
int distinctColors(const QImage& img) {
  QSet<QRgb> colors;
  for (int y = 0; y < img.height(); y += 4)
    for (int x = 0; x < img.width(); x += 4) colors.insert(img.pixel(x, y));
  return colors.size();
}

}  // namespace

class WindowTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

 private slots:
  void initTestCase() {
    registerAllNodes(registry_);
    QFile::remove(MainWindow::recoveryPath());
  }

  void aShortRunFillsTheLearningCurve() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.show();
    QVERIFY(w.openFile(source("graphs/maze2d/dcob.json")));
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    QVERIFY(w.startRun(20));
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 20, 20000);
    QTRY_COMPARE(w.runner()->state(), RunController::State::Finished);
    QCOMPARE(w.plot()->rawGraph(0)->dataCount(), 20);
    // The maze view's picture of the run shows layout 0's walls where they are: each wall's
    // midpoint is dark.
    const QImage m = w.mazeView()->toImage(900);
    const QRectF plane = w.mazeView()->planeRect(m.size());
    for (const maze2d::Wall& wall : maze2d::shippedLayout(0).walls) {
      const Eigen::Vector2d mid = 0.5 * (wall.p1 + wall.p2);
      const QPoint at(static_cast<int>(std::lround(plane.left() + (mid.x() + 1) / 2 * plane.width())),
                      static_cast<int>(std::lround(plane.bottom() - (mid.y() + 1) / 2 * plane.height())));
      const QColor c = m.pixelColor(at);
      QVERIFY2(c.red() < 70 && c.green() < 70 && c.blue() < 70, qPrintable(c.name()));
    }
  }

  void aRunCanBePausedAndSteppedByEpisode() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(w.openFile(source("graphs/tutorial/chain_walk.json")));
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    QVERIFY(w.startRun(100, /*paused=*/true));
    QTest::qWait(100);
    QCOMPARE(finished.count(), 0);
    w.runner()->stepEpisode();
    QTRY_COMPARE(finished.count(), 1);
    QTest::qWait(100);
    QCOMPARE(finished.count(), 1);
    w.runner()->stepAction();
    QTest::qWait(100);
    QCOMPARE(finished.count(), 1);  // one action does not finish an episode of this walk
    w.runner()->run();
    // The episodes arrive as queued signals: wait for those. The engine writes its last
    // checkpoint after the last episode and only then says Finished: wait for that too.
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 100, 20000);
    QTRY_COMPARE(w.runner()->state(), RunController::State::Finished);
  }

  void canvasEditsDuringARunReachTheEngineAtASafePoint() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(w.openFile(source("graphs/tutorial/chain_walk.json")));
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    QVERIFY(w.startRun(50, /*paused=*/true));
    w.undoStack()->push(new AddItemsCommand(w.document(), {{"ticks", "Counter", Json::object(), {}}},
                                            {{"loop.control_step", "ticks.tick"}}, "add"));
    w.runner()->stepEpisode();
    QTRY_COMPARE(finished.count(), 1);
    int ticks = -1;
    w.runner()->inspect([&](Graph& g) {
      if (Module* m = g.find("ticks")) ticks = static_cast<OutPort<int>*>(m->port("count"))->get();
    });
    QVERIFY2(ticks > 0, "the counter added on the canvas counted the episode's steps");
  }

  void modulesTheEngineAddsAppearOnTheCanvas() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(w.openFile(source("graphs/tutorial/chain_walk.json")));
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    QVERIFY(w.startRun(50, /*paused=*/true));
    // As a learning strategy would: the engine itself grows the graph.
    w.runner()->post(AddModule{"generated", "Counter", Json::object()});
    w.runner()->post(Connect{"loop.episode_end", "generated.tick"});
    w.runner()->stepEpisode();
    QTRY_VERIFY(w.document()->node("generated") != nullptr);
    QTRY_VERIFY(std::find(w.document()->links().begin(), w.document()->links().end(),
                          DocLink{"loop.episode_end", "generated.tick"}) != w.document()->links().end());
  }

  void aProbedOutPortIsPlottedDuringARun() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(w.openFile(source("graphs/maze2d/dcob.json")));
    QCOMPARE(w.probe("learner"), 3);  // alpha, tau, td_error
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    QVERIFY(w.startRun(30));
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 30, 20000);
    const int td = w.probePlot()->findSeries("learner.td_error");
    QVERIFY(td >= 0);
    QTRY_VERIFY(w.probePlot()->graph(td)->dataCount() > 0);
    // The schedules of section 4.5.1, as the probes read them: every alpha sampled is
    // 0.3 exp(-0.002 n) and every tau 0.1 exp(-0.005 n) for the episode n it was read in, and n
    // never goes back as the simulated time runs on.
    for (const auto& [label, x0, decay] : {std::tuple{"learner.alpha", 0.3, 0.002},
                                           std::tuple{"learner.tau", 0.1, 0.005}}) {
      const int series = w.probePlot()->findSeries(label);
      QVERIFY2(series >= 0, label);
      const auto data = w.probePlot()->graph(series)->data();
      QVERIFY2(data->size() > 0, label);
      double last_n = 0, last_t = -1;
      for (auto it = data->constBegin(); it != data->constEnd(); ++it) {
        const double n = -std::log(it->value / x0) / decay;
        QVERIFY2(std::abs(n - std::round(n)) < 1e-6 && n > -1e-6 && n < 29 + 1e-6,
                 qPrintable(QString("%1 = %2 at t = %3").arg(label).arg(it->value).arg(it->key)));
        QVERIFY2(n >= last_n - 1e-6 && it->key >= last_t, label);
        last_n = n;
        last_t = it->key;
      }
    }
  }

  // Everything through the user's own gestures: the palette's search and Enter, Auto-Layout's
  // shortcut, each link dragged from port to port on the canvas, directions typed into the
  // Inspector. What it built must then run exactly as the shipped tutorial does (the tutorial
  // is the palette's defaults with 4 directions), row for row, with the same node ids.
  void aNewUserBuildsTheTutorialFromAnEmptyCanvasSavesAndRunsItHeadless() {
    auto w = test::shownWindow(registry_);
    QVERIFY(w);
    QTemporaryDir dir;
    auto* palette = w->findChild<Palette*>();
    QVERIFY(palette);
    for (const char* type : {"EpisodeLoop", "Maze2D", "NGnet", "RadialActions", "LinearQ", "QLambda"}) {
      palette->setFilter(type);
      QVERIFY2(palette->visibleTypes().contains(type), type);
      QTest::keyClick(palette->searchBox(), Qt::Key_Return);
    }
    QCOMPARE(static_cast<int>(w->document()->nodes().size()), 6);
    QHash<QString, QString> id;  // the ids the canvas gave them, by type
    for (const DocNode& n : w->document()->nodes()) id[n.type] = n.id;
    w->view()->setFocus(Qt::MouseFocusReason);
    QTest::keyClick(w->view()->viewport(), Qt::Key_L, Qt::ControlModifier | Qt::ShiftModifier);
    const std::pair<const char*, const char*> links[] = {
        {"EpisodeLoop.episode_start", "Maze2D.episode_start"},
        {"EpisodeLoop.episode_start", "QLambda.episode_start"},
        {"EpisodeLoop.control_step", "RadialActions.control_step"},
        {"EpisodeLoop.control_step", "Maze2D.control_step"},
        {"RadialActions.command", "Maze2D.command"}, {"Maze2D.state", "NGnet.state"},
        {"NGnet.features", "QLambda.features"}, {"NGnet.size", "LinearQ.feature_count"},
        {"LinearQ.avf", "QLambda.avf"}, {"RadialActions.size", "LinearQ.action_count"},
        {"QLambda.action", "RadialActions.execute"}, {"QLambda.action", "EpisodeLoop.action"},
        {"RadialActions.action_end", "QLambda.action_end"}, {"Maze2D.reward", "QLambda.reward"},
        {"Maze2D.reward", "EpisodeLoop.reward"}, {"Maze2D.end", "EpisodeLoop.end_episode"},
        {"EpisodeLoop.episode_end", "QLambda.episode_end"}};
    auto label = [&](const char* typed) {
      const QString t(typed);
      return id[t.section('.', 0, 0)] + "." + t.section('.', 1);
    };
    QWidget* vp = w->view()->viewport();
    for (const auto& [from, to] : links) {
      PortItem* a = w->scene()->portItem(label(from));
      PortItem* b = w->scene()->portItem(label(to));
      QVERIFY2(a && b, from);
      // The user scrolls and zooms until both ends are in sight, then drags.
      w->view()->fitInView(QRectF(a->anchor(), b->anchor()).normalized().adjusted(-150, -100, 150, 100),
                           Qt::KeepAspectRatio);
      const QPoint p = w->view()->mapFromScene(a->anchor()), q = w->view()->mapFromScene(b->anchor());
      QTest::mousePress(vp, Qt::LeftButton, {}, p);
      QTest::mouseMove(vp, (p + q) / 2);
      QTest::mouseMove(vp, q);
      QTest::mouseRelease(vp, Qt::LeftButton, {}, q);
      const DocLink made{label(from), label(to)};
      QVERIFY2(std::find(w->document()->links().begin(), w->document()->links().end(), made) !=
                   w->document()->links().end(),
               qPrintable(made.from + " -> " + made.to));
    }
    QCOMPARE(static_cast<int>(w->document()->links().size()), 17);
    // A click on the node selects it; 4 typed over the 16 of the directions field, then Enter.
    NodeItem* radial = w->scene()->nodeItem(id["RadialActions"]);
    QVERIFY(radial);
    w->view()->fitInView(radial->sceneBoundingRect().adjusted(-50, -50, 50, 50), Qt::KeepAspectRatio);
    QTest::mouseClick(vp, Qt::LeftButton, {},
                      w->view()->mapFromScene(radial->sceneBoundingRect().center()));
    QTRY_COMPARE(w->inspector()->shownNode(), id["RadialActions"]);
    QCoreApplication::processEvents();
    auto* directions = qobject_cast<QSpinBox*>(w->inspector()->editor("directions"));
    QVERIFY(directions);
    directions->setFocus(Qt::MouseFocusReason);
    directions->selectAll();
    QTest::keyClicks(directions, "4");
    QTest::keyClick(directions, Qt::Key_Return);
    QVERIFY(w->document()->node(id["RadialActions"])->params["directions"] == Json(4));
    QVERIFY(w->document()->validate().empty());
    const QString file = dir.filePath("my_tutorial.json");
    QVERIFY(w->saveTo(file));
    QVERIFY(!w->document()->isDirty());

    // The shipped tutorial with the same ids.
    std::string text = test::readText(SKYGRAPH_SOURCE_DIR "/graphs/tutorial/maze2d_radial.json");
    Json tutorial = Json::parse(text);
    const std::map<std::string, QString> ids = {{"loop", id["EpisodeLoop"]}, {"maze", id["Maze2D"]},
                                                {"bf", id["NGnet"]}, {"radial", id["RadialActions"]},
                                                {"q", id["LinearQ"]}, {"learner", id["QLambda"]}};
    auto renamed = [&](const std::string& l) {
      const auto dot = l.find('.');
      return ids.at(l.substr(0, dot)).toStdString() + l.substr(dot);
    };
    for (Json& n : tutorial["nodes"]) n["id"] = ids.at(n["id"].get<std::string>()).toStdString();
    for (Json& l : tutorial["links"]) {
      l["from"] = renamed(l["from"]);
      l["to"] = renamed(l["to"]);
    }
    tutorial.erase("ui");
    const QString shipped = dir.filePath("tutorial.json");
    QFile out(shipped);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(QByteArray::fromStdString(tutorial.dump(1)));
    out.close();
    for (const auto& [graph, run_dir] : {std::pair{file, QString("run")}, {shipped, QString("shipped")}}) {
      QProcess run;
      run.start(SKYGRAPH_RUN_BINARY, {"run", graph, "--episodes", "20", "--seed", "1", "--out",
                                      dir.filePath(run_dir)});
      QVERIFY(run.waitForFinished(60000));
      QCOMPARE(run.exitCode(), 0);
    }
    const std::string rows = test::csvWithoutWallTime(dir.filePath("run").toStdString());
    QCOMPARE(std::count(rows.begin(), rows.end(), '\n'), 21L);
    QCOMPARE(QString::fromStdString(rows),
             QString::fromStdString(test::csvWithoutWallTime(dir.filePath("shipped").toStdString())));
  }

  void aGraphWithProblemsOpensListsThemAndRefusesToRun() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(w.openFile(source("tests/engine/bad_graphs/several_problems.json")));
    // The loader's seven, and what keeps the learner from learning: no reward, no action out.
    QCOMPARE(w.problemsList()->count(), 9);
    QVERIFY(w.problemsList()->item(7)->text().contains("slot 'reward' is not linked"));
    QVERIFY(w.problemsList()->item(8)->text().contains("signal 'action' is not linked"));
    QVERIFY(!w.startRun(5));
  }

  void crashRecoveryRestoresTheLastEdit() {
    Json edited;
    {
      MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
      QVERIFY(w.openFile(source("graphs/tutorial/chain_walk.json")));
      w.undoStack()->push(new SetParamCommand(w.document(), "learner", "alpha", Json(0.7)));
      edited = w.document()->toJson();
      // Destroyed without close(): as if the app had crashed, so the recovery copy stays.
    }
    QVERIFY(QFile::exists(MainWindow::recoveryPath()));
    MainWindow again(registry_, {.offer_recovery = false, .restore_settings = false});
    QVERIFY(again.restoreRecovery());
    QVERIFY(again.document()->node("learner")->params["alpha"] == Json(0.7));
    QCOMPARE(QString::fromStdString(again.document()->toJson().dump()),
             QString::fromStdString(edited.dump()));
    QVERIFY(again.document()->isDirty());
    again.close();
    QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
  }

  void scriptedModeSavesScreenshotsThatShowSomething() {
    QTemporaryDir dir;
    const QString win = dir.filePath("window.png"), plot = dir.filePath("plot.png"),
                  maze = dir.filePath("maze.png");
    QProcess p;
    p.start(SKYGRAPH_APP_BINARY, {source("graphs/maze2d/dcob.json"), "--run-episodes", "60",
                                  "--screenshot", win, "--screenshot-plot", plot,
                                  "--screenshot-maze", maze});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    for (const QString& f : {win, plot, maze}) {
      QImage img(f);
      QVERIFY2(!img.isNull(), qPrintable(f));
      QVERIFY2(distinctColors(img) > 20, qPrintable(f));
    }
  }
};

QTEST_MAIN(WindowTest)
#include "window_test.moc"
