// The app's speed: loading a graph of 500 nodes and 1000 links into the document and canvas,
// repainting the canvas at 1920x1080, routing 2,500 links with and without bundling, and a
// run's episodes per second with the app attached (engine thread, learning curve, maze view)
// against the same run with no app.
//   QT_QPA_PLATFORM=offscreen bench_canvas [--json FILE]
#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QPainter>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/document/graph_document.h"
#include "app/run/vector_state.h"
#include "app/window/main_window.h"
#include "engine/file/graph_file.h"
#include "nodes/register_all.h"

using namespace skygraph;

namespace {

Json bigGraph(int nodes, int links) {
  Json doc = {{"skygraph", 1}, {"name", "big"}, {"nodes", Json::array()}, {"links", Json::array()}};
  doc["nodes"].push_back({{"id", "loop"}, {"type", "EpisodeLoop"}});
  for (int i = 1; i < nodes; ++i)
    doc["nodes"].push_back({{"id", "r" + std::to_string(i)}, {"type", "Repeater"}});
  // Each Repeater's `step` feeds two later ones: any signal may reach a trigger slot.
  for (int k = 0; k < links; ++k) {
    const int a = 1 + k % (nodes - 2);
    const int b = 1 + (a + 1 + k / (nodes - 2) * 7) % (nodes - 1);
    if (a == b) continue;
    doc["links"].push_back({{"from", "r" + std::to_string(a) + ".step"},
                            {"to", "r" + std::to_string(b) + ".run"}});
  }
  return doc;
}

double headlessEpisodesPerSecond(const NodeRegistry& reg, const std::string& file, long episodes) {
  LoadResult r = loadGraphFile(file, reg);
  r.graph->resetAll();
  app::clearUpperVectorState();  // Qt's painting just above left it dirty on this thread
  auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
  const auto t0 = std::chrono::steady_clock::now();
  for (long e = 0; e < episodes; ++e) loop->runEpisode(e);
  return episodes / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  QApplication qapp(argc, argv);
  app::clearUpperVectorState();
  std::string json_file;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--json") json_file = argv[i + 1];
  NodeRegistry reg;
  registerAllNodes(reg);

  // Load: the document, the canvas items, and the problems check, as opening a file does.
  const Json big = bigGraph(500, 1000);
  app::GraphDocument doc(reg);
  QUndoStack undo;
  app::GraphScene scene(&doc, &undo);
  app::GraphView view(&scene);
  view.resize(1920, 1080);
  QElapsedTimer t;
  t.start();
  doc.fromJson(big);
  const auto problems = doc.validate();
  const double load_ms = t.nsecsElapsed() / 1e6;
  const int link_count = static_cast<int>(doc.links().size());

  // Repaint: the whole view, fitted to the graph, into an image the size of a 1080p screen.
  view.fitAll();
  QImage img(1920, 1080, QImage::Format_ARGB32_Premultiplied);
  const int reps = 10;
  t.restart();
  for (int i = 0; i < reps; ++i) {
    QPainter p(&img);
    view.render(&p);
  }
  const double repaint_ms = t.nsecsElapsed() / 1e6 / reps;

  // Bundling on 2,500 links: every link routed anew (what an edit costs) and a repaint, with
  // bundling off and on.
  app::GraphDocument bdoc(reg);
  QUndoStack bundo;
  app::GraphScene bscene(&bdoc, &bundo);
  app::GraphView bview(&bscene);
  bview.resize(1920, 1080);
  Json spread = bigGraph(1000, 2500);
  // On a grid, as a laid-out graph is, rather than all at the origin.
  for (size_t i = 0; i < spread["nodes"].size(); ++i)
    spread["ui"]["nodes"][spread["nodes"][i]["id"].get<std::string>()] = {
        {"x", 260.0 * (i % 40)}, {"y", 180.0 * (i / 40)}};
  bdoc.fromJson(spread);
  bview.fitAll();
  auto routeAndPaint = [&](double& route_ms, double& paint_ms) {
    t.restart();
    bscene.rerouteLinks();
    route_ms = t.nsecsElapsed() / 1e6;
    t.restart();
    for (int i = 0; i < reps; ++i) {
      QPainter p(&img);
      bview.render(&p);
    }
    paint_ms = t.nsecsElapsed() / 1e6 / reps;
  };
  double route_off_ms, paint_off_ms, route_on_ms, paint_on_ms;
  routeAndPaint(route_off_ms, paint_off_ms);
  t.restart();
  bscene.setLinkBundling(true);
  const double bundle_on_ms = t.nsecsElapsed() / 1e6;
  routeAndPaint(route_on_ms, paint_on_ms);
  const int bundle_links = static_cast<int>(bdoc.links().size());

  // A run with the app attached and plotting, against the same run with no app.
  const std::string dcob = std::string(SKYGRAPH_SOURCE_DIR) + "/graphs/maze2d/dcob.json";
  const long episodes = 10000;
  const double bare = headlessEpisodesPerSecond(reg, dcob, episodes);
  app::MainWindow w(reg, {.offer_recovery = false, .restore_settings = false});
  w.resize(1600, 1000);
  w.show();
  w.openFile(QString::fromStdString(dcob));
  // Throughput: the app as it is, plotting and drawing the maze.
  QSignalSpy finished(w.runner(), &app::RunController::episodeFinished);
  t.restart();
  w.startRun(episodes);
  while (finished.count() < episodes) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  const double attached = episodes / (t.nsecsElapsed() / 1e9);
  // Responsiveness in a second run: the longest gap between ticks of a 5 ms timer whose every
  // tick repaints the canvas, as a user's pan would, while the engine runs flat out.
  QElapsedTimer gap;
  double longest_ms = 0;
  QTimer tick;
  tick.setInterval(5);
  QObject::connect(&tick, &QTimer::timeout, [&] {
    longest_ms = std::max(longest_ms, gap.nsecsElapsed() / 1e6);
    w.view()->viewport()->repaint();
    gap.restart();
  });
  finished.clear();
  w.startRun(episodes);
  gap.start();
  tick.start();
  while (finished.count() < episodes) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  tick.stop();

  // A graph of 10,000 nodes opened in the window as a user opens a file (read, problems, the
  // paused preview run, canvas items) and fitted; the bound is 2 s.
  QTemporaryDir tmp;
  const QString huge_file = tmp.filePath("huge.json");
  std::ofstream(huge_file.toStdString()) << bigGraph(10000, 10000).dump(2);
  app::MainWindow hw(reg, {.offer_recovery = false, .restore_settings = false});
  hw.resize(1600, 1000);
  hw.show();
  QCoreApplication::processEvents();
  t.restart();
  const bool huge_ok = hw.openFile(huge_file);
  const double open_ms = t.nsecsElapsed() / 1e6;
  hw.view()->fitAll();
  QCoreApplication::processEvents();
  const double huge_ms = t.nsecsElapsed() / 1e6;

  std::printf("window: 10000 nodes opened and fitted in %.0f ms (%s; %.0f ms to open, the rest "
              "the first paint and deferred work)\n",
              huge_ms, huge_ok ? "ok" : "refused", open_ms);
  std::printf("canvas: %d nodes, %d links loaded in %.1f ms (%zu problems); repaint at 1920x1080 "
              "%.2f ms\n",
              static_cast<int>(doc.nodes().size()), link_count, load_ms, problems.size(),
              repaint_ms);
  std::printf("bundling: %d links routed in %.1f ms off, %.1f ms on (turned on in %.1f ms); "
              "repaint %.2f ms off, %.2f ms on\n",
              bundle_links, route_off_ms, route_on_ms, bundle_on_ms, paint_off_ms, paint_on_ms);
  std::printf("dcob.json, %ld episodes: %.0f episodes/s with the app attached, %.0f with no app "
              "(%.0f%%); longest GUI frame during the run %.1f ms\n",
              episodes, attached, bare, 100 * attached / bare, longest_ms);
  if (!json_file.empty()) {
    Json out = {{"load_ms", load_ms},          {"open_10000_ms", huge_ms},
                {"repaint_ms", repaint_ms},    {"episodes_per_s_app", attached},
                {"route_2500_ms", route_off_ms}, {"route_2500_bundled_ms", route_on_ms},
                {"episodes_per_s_bare", bare}, {"longest_frame_ms", longest_ms}};
    std::ofstream(json_file) << out.dump(2) << "\n";
  }
  return 0;
}
