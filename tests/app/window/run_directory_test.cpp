// A run done in the app is recorded like `skygraph-run run`: the same files, the same episodes
// for the same graph and seed, and `skygraph-run resume` continues a run stopped in class.
// Driven through the window's toolbar, spin boxes and menus.
#include <QAction>
#include <QDir>
#include <QFile>
#include <QListWidget>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QToolBar>
#include <QToolButton>
#include <cstdlib>
#include <sstream>

#include "app/plots/learning_curve.h"
#include "app/window/main_window.h"
#include "engine/run/episodes_csv.h"
#include "engine/run/runner.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"
#include "tests/support/run_helpers.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

// episodes.csv without its wall_time column, the one thing two runs may not share.
QString rowsWithoutWallTime(const QString& dir) {
  return QString::fromStdString(test::csvWithoutWallTime(dir.toStdString()));
}
int episodesIn(const QString& dir) {
  return static_cast<int>(episodeReturns(dir.toStdString()).size());
}

}  // namespace

class RunDirectoryTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  std::unique_ptr<MainWindow> w_;
  std::unique_ptr<QTemporaryDir> tmp_;
  const QString graph_ = QString(SKYGRAPH_SOURCE_DIR) + "/graphs/maze2d/dcob.json";

  QString runs() const { return tmp_->path() + "/runs"; }

  // What the user types into a spin box of the run toolbar.
  void type(const char* name, int value) {
    auto* box = w_->findChild<QSpinBox*>(name);
    QVERIFY(box);
    box->setFocus();
    QTest::keyClick(box, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(box, QString::number(value));
    QTest::keyClick(box, Qt::Key_Return);
    QCOMPARE(box->value(), value);
  }
  void click(const char* action) {
    auto* a = w_->findChild<QAction*>(action);
    QVERIFY(a);
    QTRY_VERIFY(a->isEnabled());  // the window takes in the run's state changes first
    auto* bar = w_->findChild<QToolBar*>("runbar");
    QWidget* button = bar ? bar->widgetForAction(a) : nullptr;
    QVERIFY(button);
    QTest::mouseClick(button, Qt::LeftButton);
  }
  // The headless run of the same graph, seed and length.
  QString headless(long episodes, std::uint64_t seed) {
    RunOptions o;
    o.graph_file = graph_.toStdString();
    o.episodes = episodes;
    o.seed = seed;
    o.out_dir = (tmp_->path() + "/headless").toStdString();
    std::ostringstream out, err;
    const int code = startRun(o, registry_, out, err);
    return code == kExitOk ? QString::fromStdString(o.out_dir.string())
                           : QString::fromStdString(err.str());
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    registerAllNodes(registry_);
  }
  void init() {
    tmp_ = std::make_unique<QTemporaryDir>();
    QSettings().setValue("run/folder", runs());
    QSettings().setValue("run/record", true);
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
    QVERIFY(w_->openFile(graph_));
  }
  void cleanup() {
    w_.reset();
    QSettings().remove("run");
  }

  void aRunInTheAppHasTheFilesAndEpisodesOfTheHeadlessRun() {
    type("episodes", 30);
    type("seed", 3);
    click("run");
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 60000);
    QTRY_VERIFY(!w_->lastRunDirectory().isEmpty());
    const QString dir = w_->lastRunDirectory();
    QVERIFY2(dir.startsWith(runs() + "/dcob-"), qPrintable(dir));
    for (const char* f : {"graph.json", "run.json", "episodes.csv", "events.jsonl",
                          "checkpoints/episode-00000030.json"})
      QVERIFY2(QFile::exists(dir + "/" + f), f);
    const QString app_rows = rowsWithoutWallTime(dir);
    QCOMPARE(episodesIn(dir), 30);
    const QString cli = headless(30, 3);
    QVERIFY2(QFileInfo(cli).isDir(), qPrintable(cli));
    QCOMPARE(app_rows, rowsWithoutWallTime(cli));
    QVERIFY(w_->findChild<QAction*>("openRunFolder")->isEnabled());
  }

  void aRunStoppedInClassIsResumedHeadlessToTheSameEpisodes() {
    type("episodes", 25);
    type("seed", 2);
    for (int i = 0; i < 6; ++i) {
      click("stepEpisode");
      QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->episodesDone(), long(i + 1), 20000);
      QTRY_COMPARE(w_->runner()->state(), RunController::State::Paused);
      QTest::qWait(20);  // the queued Running and Paused reach the toolbar
    }
    click("stop");
    QTRY_COMPARE(w_->runner()->state(), RunController::State::Idle);
    const QString dir = w_->lastRunDirectory();
    QVERIFY(QFile::exists(dir + "/checkpoints/episode-00000006.json"));
    QCOMPARE(episodesIn(dir), 6);
    std::ostringstream out, err;
    QCOMPARE(resumeRun(dir.toStdString(), std::nullopt, false, registry_, out, err), int(kExitOk));
    QCOMPARE(rowsWithoutWallTime(dir), rowsWithoutWallTime(headless(25, 2)));
  }

  void aRecordedRunIsPlottedLaterAndBadFilesAreNamed() {
    const QString cli = headless(12, 4);
    QVERIFY2(QFileInfo(cli).isDir(), qPrintable(cli));
    QCOMPARE(w_->plotRunDirectory(cli), QString());
    const int run = w_->plot()->findRun("headless");
    QVERIFY(run >= 0);
    QCOMPARE(w_->plot()->pointCount(run), 12);
    // A folder that is no run, a row cut short, a value that is no number: each named, by line.
    QVERIFY(w_->plotRunDirectory(tmp_->path()).contains("has no episodes.csv"));
    QFile csv(cli + "/episodes.csv");
    QVERIFY(csv.open(QIODevice::Append));
    csv.write("12,3.5,100\n");
    csv.close();
    QVERIFY2(w_->plotRunDirectory(cli).contains("episodes.csv:14: 3 columns"),
             qPrintable(w_->plotRunDirectory(cli)));
    QVERIFY(csv.open(QIODevice::WriteOnly));
    csv.write("episode,return,steps,actions,sim_time,wall_time\n0,nan,1,1,0.1,0.2\n");
    csv.close();
    QVERIFY(w_->plotRunDirectory(cli).contains("episodes.csv:2: return 'nan' is not a number"));
    QCOMPARE(w_->plot()->pointCount(run), 12);  // a refused file adds nothing
  }

  void aSweepOpensAsItsConditionsMeansWithBands() {
    const QString file = tmp_->path() + "/chain.sweep.json";
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"skygraph_sweep": 1, "name": "chain", "episodes": 20, "seeds": [1, 2],
      "conditions": [{"id": "slip", "graph": "%1"}, {"id": "noslip", "graph": "%1",
                      "set": {"slip": 0}}]})")
                .arg(QString(SKYGRAPH_SOURCE_DIR) + "/graphs/tutorial/chain_walk.json")
                .toUtf8());
    f.close();
    const QString out = tmp_->path() + "/sweep";
    const QString cmd = QString("'%1' sweep '%2' --out '%3' > /dev/null 2>&1")
                            .arg(SKYGRAPH_RUN_BINARY, file, out);
    QCOMPARE(std::system(cmd.toUtf8().constData()), 0);
    QCOMPARE(w_->openSweep(out), QString());
    for (const char* run : {"slip seed 1", "slip seed 2", "noslip seed 1", "noslip seed 2"}) {
      const int i = w_->plot()->findRun(run);
      QVERIFY2(i >= 0, run);
      QCOMPARE(w_->plot()->pointCount(i), 20);
    }
    QCOMPARE(w_->plot()->aggregate(), LearningCurvePlot::Aggregate::MeanStderr);
    QVERIFY(w_->openSweep(tmp_->path()).contains("has no sweep.json"));
  }

  void withRecordingOffARunWritesNothing() {
    auto* record = w_->findChild<QAction*>("recordRuns");
    QVERIFY(record && record->isChecked());
    record->trigger();
    QVERIFY(!record->isChecked());
    type("episodes", 3);
    click("run");
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QVERIFY(!QDir(runs()).exists());
    QVERIFY(w_->lastRunDirectory().isEmpty());
  }

  void aRunFolderThatCannotBeMadeIsReportedAndTheRunGoesOn() {
    QFile blocker(runs());  // a file where the folder should be
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    type("episodes", 4);
    click("run");
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
    QCOMPARE(w_->runner()->episodesDone(), 4L);
    auto listed = [&] {
      for (int i = 0; i < w_->problemsList()->count(); ++i)
        if (w_->problemsList()->item(i)->text().contains("This run is not recorded") &&
            w_->problemsList()->item(i)->text().contains(runs()))
          return true;
      return false;
    };
    QTRY_VERIFY(listed());
  }
};

QTEST_MAIN(RunDirectoryTest)
#include "run_directory_test.moc"
