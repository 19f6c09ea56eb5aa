// Run > Open a sweep on a sweep still running: skygraph-run sweep goes on in the background
// while the window's learning curve grows with it, and stops following once the sweep's
// status.json says it finished, with every episode of every run plotted.
#include <fcntl.h>
#include <qcustomplot.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QFile>
#include <QLabel>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <set>

#include "app/plots/learning_curve.h"
#include "app/run/sweep_follower.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

class SweepFollowTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QTemporaryDir tmp_;

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void aRunningSweepsCurvesGrowUntilItFinishes() {
    // Three runs one after another, each a few seconds of Maze2D with 64 wire-fitting
    // directions (the slowest condition of figure 4.4).
    const QString file = tmp_.path() + "/wf64.sweep.json";
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"skygraph_sweep": 1, "name": "wf64", "episodes": 1000, "seeds": [1, 2, 3],
      "checkpoint_every": 100,
      "conditions": [{"id": "wf", "graph": "%1", "set": {"directions": 64}}]})")
                .arg(QString(SKYGRAPH_SOURCE_DIR) + "/graphs/maze2d/wf_radial.json")
                .toUtf8());
    f.close();
    const QString out = tmp_.path() + "/sweep";
    const pid_t pid = fork();
    if (pid == 0) {
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "sweep", file.toUtf8().constData(), "--jobs", "1",
            "--out", out.toUtf8().constData(), static_cast<char*>(nullptr));
      _exit(127);
    }
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(out + "/sweep.json"), 20000);

    auto w = test::shownWindow(registry_);
    QVERIFY(w);
    QCOMPARE(w->openSweep(out), QString());
    SweepFollower* follower = w->sweepFollower();
    QVERIFY(follower);
    QVERIFY2(follower->following(), "the sweep finished before the window opened it");
    LearningCurvePlot* plot = w->plot();
    const auto plotted = [&] {
      long n = 0;
      for (int i = 0; i < plot->runCount(); ++i) n += plot->pointCount(i);
      return n;
    };
    std::set<long> seen;
    QElapsedTimer clock;
    clock.start();
    while (follower->following() && clock.elapsed() < 180000) {
      seen.insert(plotted());
      QTest::qWait(100);
    }
    QVERIFY2(!follower->following(), "still following after three minutes");
    int status = 0;
    QCOMPARE(waitpid(pid, &status, 0), pid);
    QCOMPARE(WEXITSTATUS(status), 0);

    // It grew while the sweep went: several counts between none and all of them.
    const long all = 3 * 1000;
    const auto between =
        std::count_if(seen.begin(), seen.end(), [&](long n) { return n > 0 && n < all; });
    QVERIFY2(between >= 3, qPrintable(QString("only %1 partial counts seen").arg(between)));
    qInfo("%d partial counts seen while the sweep ran, over %lld ms", int(between),
          clock.elapsed());
    // And ends with every episode of every run, the condition's mean over all of them.
    QCOMPARE(plotted(), all);
    QCOMPARE(follower->episodesRead(), all);
    QCOMPARE(plot->runCount(), 3);
    for (const char* run : {"wf seed 1", "wf seed 2", "wf seed 3"}) {
      const int i = plot->findRun(run);
      QVERIFY2(i >= 0, run);
      QCOMPARE(plot->pointCount(i), 1000);
    }
    plot->flush();
    QCOMPARE(plot->meanGraph(0)->data()->size(), 1000);
    const auto says = [&](const QString& text) {
      for (const QLabel* l : w->statusBar()->findChildren<QLabel*>())
        if (l->text() == text) return true;
      return false;
    };
    QVERIFY(says("Plotted 3 runs of the sweep 'wf64'"));
    QVERIFY(follower->lastError().isEmpty());
    // Another sweep or a new graph stops it and drops it; a finished sweep opens as it is.
    QCOMPARE(w->openSweep(out), QString());
    QVERIFY(!w->sweepFollower()->following());
    QCOMPARE(plotted(), all);
  }
};

QTEST_MAIN(SweepFollowTest)
#include "sweep_follow_test.moc"
