// The whole window, as a user drives it: open, run, watch, recover, take screenshots.
#include <QFile>
#include <QImage>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <cmath>
#include <tuple>
#include <qcustomplot.h>

#include "app/document/commands.h"
#include "engine/core/graph.h"
#include "app/canvas/palette.h"
#include "app/plots/learning_curve.h"
#include "app/plots/probe_plot.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"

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

  void aNewUserBuildsTheTutorialFromAnEmptyCanvasSavesAndRunsItHeadless() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.show();
    QTemporaryDir dir;
    // The palette alone: search, then Enter, for each node of the maze tutorial.
    auto* palette = w.findChild<Palette*>();
    QVERIFY(palette);
    for (const char* type : {"EpisodeLoop", "Maze2D", "NGnet", "RadialActions", "LinearQ", "QLambda"}) {
      palette->setFilter(type);
      QVERIFY2(palette->visibleTypes().contains(type), type);
      QTest::keyClick(palette->searchBox(), Qt::Key_Return);
    }
    QCOMPARE(static_cast<int>(w.document()->nodes().size()), 6);
    // The ids the canvas gave them, by type.
    QHash<QString, QString> id;
    for (const DocNode& n : w.document()->nodes()) id[n.type] = n.id;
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
    for (const auto& [from, to] : links) {
      const auto refused = w.document()->checkLink(label(from), label(to));
      QVERIFY2(!refused, qPrintable(refused.value_or("")));
      w.undoStack()->push(new AddLinkCommand(w.document(), {label(from), label(to)}));
    }
    w.undoStack()->push(new SetParamCommand(w.document(), id["RadialActions"], "directions", Json(4)));
    QVERIFY(w.document()->validate().empty());
    const QString file = dir.filePath("my_tutorial.json");
    QVERIFY(w.saveTo(file));
    QVERIFY(!w.document()->isDirty());
    QProcess run;
    run.start(SKYGRAPH_RUN_BINARY, {"run", file, "--episodes", "20", "--out", dir.filePath("run")});
    QVERIFY(run.waitForFinished(60000));
    QCOMPARE(run.exitCode(), 0);
    QVERIFY(QFile::exists(dir.filePath("run/episodes.csv")));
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
