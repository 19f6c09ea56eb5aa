// The robot view: a graph with a simulated robot draws it (on the engine thread, throttled),
// the picture reaches the view, exports as PNG; a graph without one says what would appear.
#include "app/robot/robot_view.h"

#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QImageReader>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <QWheelEvent>

#include "app/maze/maze_view.h"
#include "app/robot/robot_sampler.h"
#include "app/run/vector_state.h"
#include "app/window/main_window.h"
#include "engine/file/graph_file.h"
#include "nodes/register_all.h"
#include "tests/support/images.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

// The humanoid's body and head are drawn blue-gray (0.55, 0.6, 0.7) and its limbs gray; the
// ground is a neutral checker (blue minus red below 12, shadows included) and the sky a band at
// the top. Pixels below the sky that are bluer than that, and darker than the haze at the
// horizon, can only be the robot's body.
int bodyPixels(const QImage& img) {
  int n = 0;
  for (int y = img.height() / 4; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb c = img.pixel(x, y);
      if (qBlue(c) - qRed(c) >= 18 && qGray(c) < 160) ++n;
    }
  return n;
}

// The height of the band of rows that hold body pixels: how large the robot is drawn.
int bodyExtent(const QImage& img) {
  int lo = img.height(), hi = -1;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb c = img.pixel(x, y);
      if (qBlue(c) - qRed(c) >= 18 && qGray(c) < 160) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
    }
  return hi - lo;
}

// Gray limbs: neutral and darker than any lit ground tile, in the middle of the picture.
int limbPixels(const QImage& img) {
  int n = 0;
  for (int y = img.height() / 4; y < img.height() * 3 / 4; ++y)
    for (int x = img.width() / 4; x < img.width() * 3 / 4; ++x) {
      const QRgb c = img.pixel(x, y);
      if (std::abs(qBlue(c) - qRed(c)) < 20 && qGray(c) > 60 && qGray(c) < 115) ++n;
    }
  return n;
}

}  // namespace

class RobotViewTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

  // Runs `episodes` of `graph` in a shown window and waits for the run to finish.
  static bool runToEnd(MainWindow& w, long episodes) {
    QSignalSpy finished(w.runner(), &RunController::episodeFinished);
    if (!w.startRun(episodes)) return false;
    if (!QTest::qWaitFor([&] { return w.runner()->state() == RunController::State::Finished; },
                         60000))
      return false;
    QTest::qWait(50);  // the settled frame's queued signal
    return finished.count() == episodes;
  }

 private slots:
  void initTestCase() {
    registerAllNodes(registry_);
    QFile::remove(MainWindow::recoveryPath());
  }

  void oneEpisodeOfTheStandingHumanoidShowsTheRobot() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<QDockWidget*>("robot");
    QVERIFY(dock);
    QVERIFY2(!dock->isVisible(), "the Robot dock waits for a graph with a robot");
    QVERIFY(w.openFile(source("graphs/humanoid/stand.json")));
    RobotView* v = w.robotView();
    v->setRenderSize(QSize(640, 480));  // the bounds below are for this size
    QVERIFY(runToEnd(w, 1));
    QTRY_VERIFY(v->hasFrame());
    QVERIFY2(dock->isVisible() && !v->visibleRegion().isEmpty() && v->seen(),
             "the Robot dock comes forward for a robot");
    QVERIFY(w.mazeView()->visibleRegion().isEmpty());
    QCOMPARE(v->presence(), RobotView::Presence::Robot);
    QVERIFY(v->placeholderText().isEmpty());
    const QImage img = v->frameImage();
    QCOMPARE(img.size(), QSize(640, 480));
    const double var = test::luminanceVariance(img);
    const int body = bodyPixels(img), limbs = limbPixels(img);
    qInfo("frame: luminance variance %.0f, body pixels %d, limb pixels %d, %.1f ms", var, body,
          limbs, v->lastFrame().render_seconds * 1000);
    QVERIFY2(var > 200, "the frame is blank or nearly so");
    QVERIFY2(body > 1000, "the robot's blue-gray body is not in the picture");
    QVERIFY2(limbs > 1000, "the robot's gray limbs are not in the picture");
    // The last episode's end, with its time over the picture.
    QVERIFY(v->lastFrame().settled);
    QCOMPARE(v->lastFrame().episode, 0);
    QVERIFY(std::abs(v->lastFrame().sim_time - 2.0) < 1e-6);
    QVERIFY2(v->overlayText().contains("episode 0") && v->overlayText().contains("2.00 s"),
             qPrintable(v->overlayText()));
    QVERIFY(v->exportButton()->isEnabled());
    // The view paints the frame: the dock's picture is not blank either.
    QVERIFY(test::luminanceVariance(v->grab().toImage()) > 100);
  }

  // The King Spider of graphs/bioloid in the same view: its blue-gray body in the middle of
  // the picture, its near-black servos around it.
  void theStandingKingSpiderShowsInTheRobotView() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(source("graphs/bioloid/stand.json")));
    RobotView* v = w.robotView();
    v->setRenderSize(QSize(640, 480));
    QVERIFY(runToEnd(w, 1));
    QTRY_VERIFY(v->hasFrame());
    QCOMPARE(v->presence(), RobotView::Presence::Robot);
    const QImage img = v->frameImage();
    int centre_body = 0, servos = 0;
    for (int y = img.height() / 4; y < img.height() * 3 / 4; ++y)
      for (int x = img.width() / 4; x < img.width() * 3 / 4; ++x) {
        const QRgb c = img.pixel(x, y);
        centre_body += qBlue(c) - qRed(c) >= 18 && qGray(c) < 160;
        servos += std::abs(qBlue(c) - qRed(c)) < 16 && qGray(c) < 67;
      }
    qInfo("King Spider frame: body pixels %d in the middle (of %d), servo pixels %d",
          centre_body, bodyPixels(img), servos);
    QVERIFY2(centre_body > 2000, "the spider's body is not in the middle of the picture");
    QVERIFY2(centre_body == bodyPixels(img), "blue-gray pixels outside the middle");
    QVERIFY2(servos > 2000, "the spider's servos are not in the picture");
    QVERIFY(std::abs(v->lastFrame().sim_time - 5.0) < 1e-6);
  }

  // The frame fills the dock, and the camera follows the robot, orbits as the mouse drags and
  // zooms with the wheel, before a run and while it is paused.
  void theCameraOrbitsAndZoomsAndTheFrameFillsTheView() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(source("graphs/humanoid/stand.json")));
    RobotView* v = w.robotView();
    QTRY_VERIFY_WITH_TIMEOUT(v->hasFrame(), 10000);  // the open graph's start, before any run
    QWidget* canvas = v->findChild<QWidget*>("robotCanvas");
    QVERIFY(canvas);
    QTRY_COMPARE(v->frameImage().size(), canvas->size().boundedTo(QSize(1280, 960)));
    const QImage before = v->frameImage();
    const double azimuth = v->request()->azimuth.load();
    const QPoint c = canvas->rect().center();
    QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, c);
    QTest::mouseMove(canvas, c + QPoint(50, 0));
    QTest::mouseMove(canvas, c + QPoint(100, 20));
    QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, c + QPoint(100, 20));
    QVERIFY(std::abs(v->request()->azimuth.load() - (azimuth - 40.0)) < 1e-9);
    // Each mouse move asked for a frame: wait for the one of the last.
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(v->lastFrame().azimuth - (azimuth - 40.0)) < 1e-9, 10000);
    QVERIFY(v->frameImage() != before);
    const QImage turned = v->frameImage();
    QWheelEvent in(QPointF(c), canvas->mapToGlobal(QPointF(c)), QPoint(), QPoint(0, 240),
                   Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(canvas, &in);
    QVERIFY(std::abs(v->request()->zoom.load() - 0.81) < 1e-9);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(v->lastFrame().zoom - 0.81) < 1e-9, 10000);
    QVERIFY(v->frameImage() != turned);
    // Closer: the robot's body spans more of the picture.
    const int near = bodyExtent(v->frameImage()), far = bodyExtent(turned);
    QVERIFY2(near > far, qPrintable(QString("%1 vs %2 px").arg(near).arg(far)));
    QTest::mouseDClick(canvas, Qt::LeftButton, Qt::NoModifier, c);
    QCOMPARE(v->request()->zoom.load(), 1.0);
    QCOMPARE(v->request()->azimuth.load(), azimuth);
  }

  void exportWritesAPngOfTheFrameAtTheSizeAskedFor() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.show();
    QVERIFY(w.openFile(source("graphs/humanoid/stand.json")));
    RobotView* v = w.robotView();
    v->setRenderSize(QSize(320, 200));
    QVERIFY(runToEnd(w, 1));
    QTRY_VERIFY(v->hasFrame());
    QTemporaryDir dir;
    const QString file = dir.filePath("robot.png");
    QString err;
    QVERIFY2(v->exportSnapshot(file, &err), qPrintable(err));
    QImageReader reader(file);
    QCOMPARE(reader.format(), QByteArray("png"));
    const QImage back = reader.read();
    QVERIFY2(!back.isNull(), qPrintable(reader.errorString()));
    QCOMPARE(back.size(), QSize(320, 200));
    QVERIFY(test::luminanceVariance(back) > 200);
    QVERIFY(bodyPixels(back) > 200);
    // A file that cannot be written is refused with the reason, not a crash.
    QVERIFY(!v->exportSnapshot(dir.filePath("no/such/dir/robot.png"), &err));
    QVERIFY2(err.contains("Cannot write"), qPrintable(err));
  }

  void aGraphWithoutARobotShowsThePlaceholderAndRefusesToExport() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.show();
    RobotView* v = w.robotView();
    // A robot first, then a maze: the maze's run must not keep showing the robot.
    QVERIFY(w.openFile(source("graphs/humanoid/stand.json")));
    QVERIFY(runToEnd(w, 1));
    QTRY_VERIFY(v->hasFrame());
    QVERIFY(w.openFile(source("graphs/maze2d/dcob.json")));
    QVERIFY(runToEnd(w, 3));
    QTRY_COMPARE(v->presence(), RobotView::Presence::NoRobot);
    QVERIFY(!v->hasFrame());
    QVERIFY(v->overlayText().isEmpty());
    QVERIFY2(v->placeholderText().contains("no rendered robot") &&
                 v->placeholderText().contains("graphs/humanoid/"),
             qPrintable(v->placeholderText()));
    QVERIFY(!v->exportButton()->isEnabled());
    QVERIFY2(v->exportButton()->toolTip().contains("no rendered robot"),
             qPrintable(v->exportButton()->toolTip()));
    QTemporaryDir dir;
    const QString file = dir.filePath("robot.png");
    QString err;
    QVERIFY(!v->exportSnapshot(file, &err));
    QVERIFY2(err.contains("no rendered robot"), qPrintable(err));
    QVERIFY(!QFile::exists(file));
    // The maze comes back in front of the placeholder, and the robot view, behind its tab, asks
    // for no live frames.
    QTRY_VERIFY(!w.mazeView()->visibleRegion().isEmpty());
    QTRY_VERIFY(v->visibleRegion().isEmpty());
    QVERIFY(!v->seen());
    // The placeholder is what the view paints.
    v->show();
    QVERIFY(!v->grab().isNull());
  }

  void beforeAnyRunTheViewExplainsItselfAndRefusesToExport() {
    RobotView v;
    v.resize(400, 300);
    v.show();
    QCOMPARE(v.presence(), RobotView::Presence::Unknown);
    QVERIFY(v.placeholderText().contains("graphs/humanoid/"));
    QString err;
    QVERIFY(!v.exportSnapshot(QDir::temp().filePath("never.png"), &err));
    QVERIFY(!err.isEmpty());
    QVERIFY(!v.exportButton()->isEnabled());
    // A frame of the wrong kind (none) is ignored; a render error is shown, not thrown.
    v.setFrame(RobotFrame{});
    QVERIFY(!v.hasFrame());
    v.setRobotPresent(true);
    v.showRenderError("the scene has no shapes");
    QVERIFY(v.placeholderText().contains("the scene has no shapes"));
  }

  // The throttle on the engine side, measured: a flat-out run of the standing humanoid with
  // the sampler drawing live frames, against the same run without it.
  void theSamplerIsThrottledByWallClockAndCostsLittle() {
    clearUpperVectorState();
    const int episodes = 3;
    auto run = [&](bool with_robot, long* frames, double* render_s, double* max_fps_seen) {
      LoadResult r = loadGraphFile(source("graphs/humanoid/stand.json").toStdString(), registry_);
      if (!r.ok()) return -1.0;
      EpisodeLoop* loop = nullptr;
      for (const auto& m : r.graph->modules())
        if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
      auto request = std::make_shared<RobotFrameRequest>();
      RobotSampler sampler(request);
      std::vector<double> stamps;
      // The GUI's part, done at once: the frame was shown.
      QObject::connect(&sampler, &RobotSampler::frameReady, [&](const RobotFrame&) {
        stamps.push_back(RobotSampler::wallClock());
        request->pending_since.store(0);
      });
      if (with_robot) loop->setSafePointHook([&] { sampler.sample(*r.graph, *loop, false); });
      r.graph->resetAll();
      QElapsedTimer t;
      t.start();
      for (int e = 0; e < episodes; ++e) loop->runEpisode(e);
      const double wall = t.nsecsElapsed() * 1e-9;
      loop->setSafePointHook(nullptr);
      *frames = sampler.framesRendered();
      *render_s = sampler.renderSeconds();
      // The highest rate over any 1 s window.
      *max_fps_seen = 0;
      for (size_t i = 0; i < stamps.size(); ++i) {
        size_t j = i;
        while (j < stamps.size() && stamps[j] - stamps[i] < 1.0) ++j;
        *max_fps_seen = std::max(*max_fps_seen, static_cast<double>(j - i));
      }
      return episodes / wall;
    };
    // Interleaved and the best of two each, as the machine's load comes and goes.
    long frames = 0, no_frames = 0;
    double render_s = 0, unused = 0, fps = 0, no_fps = 0, without = 0, with = 0;
    for (int round = 0; round < 2; ++round) {
      long f = 0;
      double rs = 0, fp = 0;
      without = std::max(without, run(false, &no_frames, &unused, &no_fps));
      QCOMPARE(no_frames, 0L);
      const double eps = run(true, &f, &rs, &fp);
      if (eps > with) {
        with = eps;
        frames = f;
        render_s = rs;
      }
      fps = std::max(fps, fp);
    }
    QVERIFY(without > 0 && with > 0);
    const double wall = episodes / with;
    qInfo("stand.json flat out: %.2f episodes/s without the robot sampler, %.2f with it "
          "(%ld frames at 640x480 in %.2f s, %.1f ms each, %.1f%% of the run; at most %.0f "
          "frames in any second)",
          without, with, frames, wall, frames ? 1000 * render_s / frames : 0.0,
          100 * render_s / wall, fps);
    QVERIFY(frames >= 1);
    QVERIFY2(fps <= 26, "more than 25 frames per wall second");
    // At most a tenth of the wall time goes into frames, give or take one frame.
    QVERIFY2(render_s <= 0.1 * wall + render_s / frames + 0.02, "the throttle lets frames eat the run");
  }

  // The same in the window: episodes per second of stand.json with the Robot dock in front and
  // with it closed (then only the settled frame at the end is drawn).
  void theWindowsRunWithTheRobotDockShownAndClosed() {
    MainWindow w(registry_, {.offer_recovery = false, .restore_settings = false});
    w.resize(1400, 900);
    w.show();
    QVERIFY(w.openFile(source("graphs/humanoid/stand.json")));
    auto* dock = w.findChild<QDockWidget*>("robot");
    const long episodes = 4;
    long live_frames = 0;
    auto rate = [&](bool shown) {
      QSignalSpy finished(w.runner(), &RunController::episodeFinished);
      QSignalSpy frames(w.robotView(), &RobotView::frameShown);
      if (!w.startRun(episodes, /*paused=*/true)) return -1.0;
      QTest::qWait(50);  // the dock comes forward
      if (!shown) dock->close();
      QTest::qWait(50);
      w.runner()->run();
      if (!QTest::qWaitFor([&] { return finished.count() == episodes; }, 60000)) return -1.0;
      QTest::qWait(100);
      live_frames = frames.count() - 2;  // all but the settled ones at the start and the end
      return episodes / finished.last().at(5).toDouble();  // the run's wall time
    };
    double shown = 0, closed = 0;
    for (int round = 0; round < 2; ++round) {
      shown = std::max(shown, rate(true));
      QVERIFY(w.robotView()->seen());
      QVERIFY2(live_frames > 0, "no live frames while the Robot dock is in front");
      closed = std::max(closed, rate(false));
      QVERIFY(!w.robotView()->seen());
      QCOMPARE(live_frames, 0L);  // closed, it costs the run nothing until the run settles
    }
    // Printed, not compared: on a shared machine the load of others swamps a 10% budget.
    qInfo("stand.json in the window: %.2f episodes/s with the Robot dock in front, %.2f with it "
          "closed",
          shown, closed);
    QVERIFY(shown > 0 && closed > 0);
  }
};

QTEST_MAIN(RobotViewTest)
#include "robot_view_test.moc"
