// The maze view's dynamics-model layer (chapter 5), fed from a real Dyna-MG (MixFS) run: where the
// model says each move takes every BF center, and the planning queue as a probe.
#include <QtTest>
#include <cmath>

#include "app/maze/maze_view.h"
#include "app/run/maze_sampler.h"
#include "app/run/probes.h"
#include "engine/file/graph_file.h"
#include "nodes/register_all.h"

using namespace skygraph;
using namespace skygraph::app;

namespace {

int orangePixels(const QImage& image) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      n += (c.red() > 220 && c.green() > 120 && c.green() < 190 && c.blue() < 80) ? 1 : 0;
    }
  return n;
}

}  // namespace

class ModelLayerTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void aLearnedMixFSModelMovesEachBfTheWayItsActionGoes() {
    LoadResult r = loadGraphFile(SKYGRAPH_SOURCE_DIR "/graphs/maze2d/dyna/dyna_mixfs.json", registry_);
    QVERIFY2(r.ok(), formatProblems(r.problems).c_str());
    EpisodeLoop* loop = nullptr;
    for (const auto& m : r.graph->modules())
      if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
    QVERIFY(loop);
    Probes probes;
    QVERIFY(probes.add(*r.graph, "planner.queue_size"));
    std::vector<ProbeSample> queue;
    const int* queue_now = nullptr;
    for (const auto& m : r.graph->modules())
      if (m->id() == "planner") queue_now = &static_cast<OutPort<int>*>(m->port("queue_size"))->get();
    QVERIFY(queue_now);
    int most = 0;
    loop->setSafePointHook([&] {
      for (const ProbeSample& s : probes.sample(*r.graph, *loop)) queue.push_back(s);
      most = std::max(most, *queue_now);
    });
    r.graph->resetAll();
    for (int e = 0; e < 30; ++e) loop->runEpisode(e);
    loop->setSafePointHook(nullptr);
    // The probe was read (it is throttled to a few samples a second of wall time), and the queue
    // held features when planning began (at most |K| = 64).
    QVERIFY(!queue.empty());
    for (const ProbeSample& s : queue) QVERIFY(s.value >= 0 && s.value <= 64);
    QVERIFY2(most > 0 && most <= 64, qPrintable(QString::number(most)));

    MazeSampler sampler;
    const auto snap = sampler.sample(*r.graph, *loop, true);
    QVERIFY(snap && snap->valid);
    QCOMPARE(snap->model_arrows.size(), size_t(4));
    // Radial action k moves along (-sin(k pi/2), cos(k pi/2)) by 0.03 per step for 10 steps:
    // N, W, S, E by 0.3. The BFs the robot's path crossed moved that way in the model; count
    // the arrows whose direction agrees (within 45 degrees) among those of length 0.15-0.45.
    const double dirs[4][2] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    for (int a = 0; a < 4; ++a) {
      int agree = 0, long_enough = 0;
      for (const GreedyArrow& g : snap->model_arrows[static_cast<size_t>(a)]) {
        const double len = std::hypot(g.dx, g.dy);
        if (len < 0.15 || len > 0.45) continue;
        ++long_enough;
        if ((g.dx * dirs[a][0] + g.dy * dirs[a][1]) / len > std::cos(M_PI / 4)) ++agree;
      }
      QVERIFY2(long_enough >= 20, qPrintable(QString("action %1: %2 arrows").arg(a).arg(long_enough)));
      QVERIFY2(agree >= 0.9 * long_enough,
               qPrintable(QString("action %1: %2 of %3 agree").arg(a).arg(agree).arg(long_enough)));
    }

    // The view draws the chosen action's arrows in orange, and the legend names the action.
    MazeView view;
    view.setShowHeatMap(false);
    view.setSnapshot(*snap);
    QVERIFY(view.layerAvailable(MazeView::Layer::Model));
    const int shown = orangePixels(view.toImage(500));
    QVERIFY2(shown > 200, qPrintable(QString::number(shown)));
    // The picture in the README (resources/screenshots/maze_model_layer.png) is this one.
    QVERIFY(view.exportPng(QDir::temp().filePath("skygraph-maze-model-layer.png"), 700));
    view.setModelAction(3);
    QCOMPARE(view.modelAction(), 3);
    view.setShowModel(false);
    const int hidden = orangePixels(view.toImage(500));
    QVERIFY2(hidden < shown / 10, qPrintable(QString("%1 vs %2").arg(hidden).arg(shown)));
  }
};

QTEST_MAIN(ModelLayerTest)
#include "model_layer_test.moc"
