// skygraph: the workbench. Draw a graph, run it, watch it learn.
//   skygraph [GRAPH] [--run-episodes N] [--seed S] [--screenshot FILE.png]
//            [--screenshot-plot FILE.png] [--screenshot-maze FILE.png]
//            [--screenshot-robot FILE.png] [--theme light|dark] [--window-size WxH]
//            [--presentation] [--start-page] [--auto-layout]
// With --run-episodes, the graph runs N episodes flat out; the screenshots are taken when they
// are done, and then the program exits (0 on success): the scripted mode for docs and tests.
#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

#include "app/canvas/graph_view.h"
#include "app/maze/maze_view.h"
#include "app/plots/learning_curve.h"
#include "app/robot/robot_view.h"
#include "app/run/vector_state.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  skygraph::app::clearUpperVectorState();
  QApplication::setApplicationName("SkyGraph");
  QApplication::setOrganizationName("SkyGraph");
  QApplication::setApplicationVersion("0.1.0");

  QCommandLineParser cli;
  cli.setApplicationDescription("SkyGraph: a workbench for modular robot learning.");
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("graph", "A graph file to open.");
  QCommandLineOption episodes("run-episodes", "Run N episodes, then take the screenshots and exit.", "N");
  QCommandLineOption seed("seed", "The run's seed.", "S", "1");
  QCommandLineOption shot("screenshot", "Save a picture of the whole window.", "FILE.png");
  QCommandLineOption shot_plot("screenshot-plot", "Save the learning curve alone.", "FILE.png");
  QCommandLineOption shot_maze("screenshot-maze", "Save the maze view alone.", "FILE.png");
  QCommandLineOption shot_robot("screenshot-robot",
                                "Save the robot view's last frame (a graph with a robot only).",
                                "FILE.png");
  QCommandLineOption theme("theme", "light or dark.", "NAME");
  QCommandLineOption size("window-size", "The window's size in scripted mode (default 1600x1000).",
                          "WxH");
  QCommandLineOption presentation("presentation",
                                  "Start in presentation mode (fonts for a projector).");
  QCommandLineOption start_page("start-page",
                                "Show the start page (with --screenshot: its picture).");
  QCommandLineOption auto_layout("auto-layout",
                                 "Lay the opened graph out (Arrange > Auto-layout).");
  cli.addOptions({episodes, seed, shot, shot_plot, shot_maze, shot_robot, theme, size, presentation,
                  start_page, auto_layout});
  cli.process(app);

  const bool scripted = cli.isSet(episodes) || cli.isSet(shot) || cli.isSet(shot_plot) ||
                        cli.isSet(shot_maze) || cli.isSet(shot_robot);
  skygraph::NodeRegistry registry;
  skygraph::registerAllNodes(registry);
  // A scripted run looks the same whatever the last interactive session left in the settings.
  skygraph::app::MainWindow window(registry,
                                   {.offer_recovery = !scripted, .restore_settings = !scripted});
  if (cli.isSet(theme)) window.setTheme(cli.value(theme));
  if (scripted) {
    // Pictures for the docs have one size whatever the screen; an interactive window keeps the
    // size and place of the last session, or fits the screen (MainWindow does that).
    int w = 1600, h = 1000;
    if (cli.isSet(size)) {
      const QStringList wh = cli.value(size).split('x');
      bool ok_w = false, ok_h = false;
      if (wh.size() == 2) {
        w = wh[0].toInt(&ok_w);
        h = wh[1].toInt(&ok_h);
      }
      if (!ok_w || !ok_h || w < 320 || h < 240 || w > 8000 || h > 8000) {
        std::fprintf(stderr, "skygraph: --window-size needs WxH, e.g. 1280x720\n");
        return 2;
      }
    }
    window.resize(w, h);
  }
  window.show();

  const QStringList files = cli.positionalArguments();
  if (!files.isEmpty() && !window.openFile(files.front()) && scripted) {
    std::fprintf(stderr, "skygraph: cannot open %s: %s\n", qPrintable(files.front()),
                 qPrintable(window.lastError()));
    return 2;
  }
  // A seed given here wins over the graph's own "run" section.
  if (cli.isSet(seed)) window.setSeed(cli.value(seed).toInt());
  if (cli.isSet(presentation)) window.setPresentation(true);
  if (cli.isSet(auto_layout)) {
    for (QAction* a : window.view()->arrangeActions())
      if (a->objectName() == "autoLayout") a->trigger();
    window.view()->fitAll();
  }
  if (cli.isSet(start_page) || (files.isEmpty() && !scripted)) window.showStartPage();
  if (!scripted) return QApplication::exec();

  bool ok = false;
  const long n = cli.value(episodes).toLong(&ok);
  if (cli.isSet(episodes) && (!ok || n < 1)) {
    std::fprintf(stderr, "skygraph: --run-episodes needs a whole number >= 1\n");
    return 2;
  }
  int code = 0;
  auto finish = [&] {
    window.repaint();
    auto save = [&](bool set, const QString& path, auto&& grab) {
      if (set && !grab(path)) {
        std::fprintf(stderr, "skygraph: cannot write %s\n", qPrintable(path));
        code = 3;
      }
    };
    save(cli.isSet(shot), cli.value(shot), [&](const QString& p) { return window.grab().save(p); });
    save(cli.isSet(shot_plot), cli.value(shot_plot),
         [&](const QString& p) { return window.plot()->exportPng(p, 1200, 700); });
    save(cli.isSet(shot_maze), cli.value(shot_maze),
         [&](const QString& p) { return window.mazeView()->exportPng(p, 900); });
    if (cli.isSet(shot_robot)) {
      QString why;
      if (!window.robotView()->exportSnapshot(cli.value(shot_robot), &why)) {
        std::fprintf(stderr, "skygraph: --screenshot-robot %s: %s\n",
                     qPrintable(cli.value(shot_robot)), qPrintable(why));
        code = 3;
      }
    }
    QApplication::exit(code);
  };
  if (cli.isSet(episodes)) {
    auto* runner = window.runner();
    // A module that cannot start is a problem of the graph, like one the loader finds.
    bool cannot_start = false;
    QObject::connect(runner, &skygraph::app::RunController::preparationFailed, &app,
                     [&](const QString& why) {
                       std::fprintf(stderr, "skygraph: the graph cannot run: %s\n", qPrintable(why));
                       cannot_start = true;
                     });
    QObject::connect(runner, &skygraph::app::RunController::stateChanged, &app,
                     [&](skygraph::app::RunController::State s) {
                       if (s == skygraph::app::RunController::State::Finished)
                         QTimer::singleShot(300, &app, finish);  // let the last plot update land
                       if (s == skygraph::app::RunController::State::Failed) {
                         code = cannot_start ? 2 : 3;
                         QTimer::singleShot(0, &app, finish);
                       }
                     });
    QTimer::singleShot(0, &app, [&] {
      if (!window.startRun(n)) {
        std::fprintf(stderr, "skygraph: the graph has problems and cannot run\n");
        QApplication::exit(2);
      }
    });
  } else {
    // Long enough for the start page's pictures and a preview's first maze frame.
    QTimer::singleShot(cli.isSet(start_page) ? 2500 : 800, &app, finish);
  }
  return QApplication::exec();
}
