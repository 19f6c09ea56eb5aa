// Opening a graph whose modules take seconds to start (7-DoF-SprDmp: 600 spring-damper BFs
// allocated at reset): the window keeps answering while the engine thread prepares it, Run waits
// until it is ready, and closing the window or opening another graph meanwhile is safe.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include "app/window/main_window.h"
#include "nodes/bf/spring_damper_cache.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

constexpr const char* kLarge = "graphs/humanoid/crawl/7dof_sprdmp_dcob.json";

// Threads of this process by name, from /proc ("Thread (pooled)" for Qt's pool).
QStringList threadNames() {
  QStringList names;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream f(e.path() / "comm");
    std::string name;
    std::getline(f, name);
    names << QString::fromStdString(name);
  }
  names.sort();
  return names;
}

// Nanoseconds this thread has waited for a CPU while runnable (the kernel's schedstat): time
// the machine's other load took, which no change to the app can give back.
long long runQueueWaitNs() {
  std::ifstream f("/proc/thread-self/schedstat");
  long long on_cpu = 0, waiting = 0;
  f >> on_cpu >> waiting;
  return waiting;
}

// The longest time between two ticks of a 1 ms timer: how long the event loop was kept from
// running, as a user feels it (input and painting wait for the same loop). On a busy machine
// part of a gap is spent waiting for a CPU; `longestBlockedMs` leaves that out: the GUI thread
// working or waiting (on a lock, a file) between two ticks, what an idle machine would show.
class TickGap {
 public:
  TickGap() {
    timer_.setInterval(1);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      const qint64 wall_ns = clock_.nsecsElapsed();
      clock_.restart();
      const long long wait = runQueueWaitNs();
      const double blocked = (wall_ns - (wait - last_wait_)) / 1e6;
      last_wait_ = wait;
      if (wall_ns / 1e6 > longest_) {
        longest_ = wall_ns / 1e6;
        longest_end_ = since_.elapsed();
      }
      longest_blocked_ = std::max(longest_blocked_, blocked);
    });
  }
  void start() {
    longest_ = longest_blocked_ = 0;
    last_wait_ = runQueueWaitNs();
    clock_.start();
    since_.start();
    timer_.start();
  }
  double longestMs() const { return longest_; }
  double longestBlockedMs() const { return longest_blocked_; }
  // When the longest gap ended, in ms since start().
  qint64 longestEndMs() const { return longest_end_; }
  qint64 sinceStartMs() const { return since_.elapsed(); }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  QElapsedTimer since_;
  long long last_wait_ = 0;
  double longest_ = 0;
  double longest_blocked_ = 0;
  qint64 longest_end_ = 0;
};

}  // namespace

class PreparationTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

  // File > Open (Ctrl+O), the path typed into the dialog, Enter: as a user opens a graph. The
  // ticks are measured from the Enter on.
  void openThroughTheDialog(MainWindow& w, const QString& path, TickGap& gap) {
    bool typed = false;
    QTimer::singleShot(0, [&] {
      QTRY_VERIFY_WITH_TIMEOUT(qobject_cast<QFileDialog*>(QApplication::activeModalWidget()),
                               10000);
      auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      auto* name = dialog->findChild<QLineEdit*>("fileNameEdit");
      QVERIFY(name);
      name->setText(path);
      gap.start();
      typed = true;
      QTest::keyClick(name, Qt::Key_Return);
    });
    w.activateWindow();
    QTest::keyClick(&w, Qt::Key_O, Qt::ControlModifier);
    QVERIFY(typed);
  }

 private slots:
  void initTestCase() {
    registerAllNodes(registry_);
    QFile::remove(MainWindow::recoveryPath());
  }

  void theWindowAnswersWhileALargeGraphIsPreparedAndRunsOnceReady() {
    auto w = test::shownWindow(registry_);
    QVERIFY(w);
    QAction* run = w->findChild<QAction*>("run");
    QVERIFY(run);
    QSignalSpy states(w->runner(), &RunController::stateChanged);
    TickGap gap;
    const long relaxed_before = bf::springDamperRelaxations();
    QElapsedTimer ready;
    ready.start();
    openThroughTheDialog(*w, source(kLarge), gap);
    QCOMPARE(w->document()->path(), source(kLarge));
    // Preparing: Run waits for it.
    QTRY_VERIFY_WITH_TIMEOUT(!states.isEmpty(), 5000);
    QCOMPARE(states.first().first().value<RunController::State>(), RunController::State::Preparing);
    QVERIFY(!run->isEnabled());
    QTRY_COMPARE_WITH_TIMEOUT(w->runner()->state(), RunController::State::Paused, 60000);
    QTRY_VERIFY(run->isEnabled());
    const qint64 prepared_ms = ready.elapsed();
    const double blocked = gap.longestBlockedMs();
    qInfo("opened and prepared in %lld ms; longest gap between event-loop ticks %.1f ms "
          "(ending %lld ms after Enter; ready at %lld ms), longest without the waits for a CPU "
          "%.1f ms",
          prepared_ms, gap.longestMs(), gap.longestEndMs(), gap.sinceStartMs(), blocked);
    // This graph's allocations ran (the first time in this process), off the GUI thread.
    QVERIFY(bf::springDamperRelaxations() > relaxed_before);
    QVERIFY2(blocked <= 50, qPrintable(QString("the event loop stood still for %1 ms").arg(blocked)));

    // Run, as a user starts it (F5): the run reloads the graph and starts once it is prepared;
    // the allocation it asks for is the one already made.
    const long relaxed = bf::springDamperRelaxations();
    w->findChild<QSpinBox*>("episodes")->setValue(1);
    w->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    QTest::keyClick(w.get(), Qt::Key_F5);
    QTRY_COMPARE_WITH_TIMEOUT(w->runner()->state(), RunController::State::Running, 20000);
    QCOMPARE(bf::springDamperRelaxations(), relaxed);
    QTRY_COMPARE_WITH_TIMEOUT(w->runner()->state(), RunController::State::Finished, 120000);
    QCOMPARE(w->runner()->episodesDone(), 1L);
  }

  void openingAnotherGraphOrClosingWhilePreparingIsSafe() {
    const QStringList threads_before = threadNames();
    {
      auto w = test::shownWindow(registry_);
      QVERIFY(w);
      // Another graph while the first is prepared: the preparation gives up, the new graph
      // opens and is ready.
      QVERIFY(w->openFile(source(kLarge)));
      QCOMPARE(w->runner()->state(), RunController::State::Preparing);
      QElapsedTimer t;
      t.start();
      QVERIFY(w->openFile(source("graphs/tutorial/chain_walk.json")));
      const qint64 switch_ms = t.elapsed();
      QTRY_COMPARE_WITH_TIMEOUT(w->runner()->state(), RunController::State::Paused, 10000);
      QCOMPARE(QFileInfo(w->document()->path()).fileName(), QString("chain_walk.json"));
      // Closing while preparing: the window goes at once, and its engine thread with it.
      QVERIFY(w->openFile(source(kLarge)));
      QCOMPARE(w->runner()->state(), RunController::State::Preparing);
      t.restart();
      w->close();
      w.reset();
      const qint64 close_ms = t.elapsed();
      qInfo("opening another graph while preparing took %lld ms, closing %lld ms", switch_ms,
            close_ms);
      // Cancelled within a few of its iterations, not after the whole allocation.
      QVERIFY2(switch_ms < 1000, qPrintable(QString::number(switch_ms)));
      QVERIFY2(close_ms < 1000, qPrintable(QString::number(close_ms)));
    }
    QTRY_COMPARE_WITH_TIMEOUT(threadNames(), threads_before, 5000);
  }
};

QTEST_MAIN(PreparationTest)
#include "preparation_test.moc"
