// The maze view's V(x) heat map and greedy arrows, from a Q set by hand on the tutorial graph
// (64 NGnet BFs, 4 radial directions). NGnet's features sum to 1 (eq. 2.4), so a theta that is
// the constant c_a over action a's block gives Q(x, a) = c_a at every x: V(x) = max_a c_a, and
// every arrow points along the best action, (-sin(a pi/2), cos(a pi/2)), 0.07 long.
#include "app/run/maze_sampler.h"

#include <QTest>
#include <cmath>

#include "engine/file/graph_file.h"
#include "nodes/fa/action_value_function.h"
#include "nodes/register_all.h"

using namespace skygraph;
using namespace skygraph::app;

class MazeSamplerTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;

  static void setQ(Graph& g, std::initializer_list<double> c) {
    fa::ActionValueFunction* q =
        static_cast<OutPort<fa::ActionValueFunction*>*>(g.findPort("q.avf"))->get();
    int a = 0;
    for (double v : c) q->parameters().segment(a++ * 64, 64).setConstant(v);
  }

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void valuesAndArrowsFollowQ() {
    LoadResult r =
        loadGraphFile(SKYGRAPH_SOURCE_DIR "/graphs/tutorial/maze2d_radial.json", registry_);
    QVERIFY(r.ok());
    r.graph->resetAll();
    auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
    // Action 1 (west) is best everywhere.
    setQ(*r.graph, {0.1, 0.5, -0.2, 0.3});
    MazeSampler sampler;
    std::optional<MazeSnapshot> s = sampler.sample(*r.graph, *loop, /*settled=*/true);
    QVERIFY(s);
    QCOMPARE(s->value_nx, 24);
    QCOMPARE(s->value_ny, 24);
    QCOMPARE(s->values.size(), size_t(24 * 24));
    for (size_t i = 0; i < s->values.size(); ++i) {
      QVERIFY2(std::abs(s->values[i] - 0.5) < 1e-12, qPrintable(QString::number(s->values[i])));
      QCOMPARE(s->greedy_action[i], 1);
    }
    QCOMPARE(s->arrows.size(), size_t(100));
    for (const GreedyArrow& a : s->arrows) {
      QVERIFY(std::abs(a.dx + 0.07) < 1e-12 && std::abs(a.dy) < 1e-12);
      QVERIFY(std::abs(a.x) < 1 && std::abs(a.y) < 1);
    }
    // The first arrow stands at the centre of the bottom-left of 10 x 10 regions.
    QVERIFY(std::abs(s->arrows[0].x + 0.9) < 1e-12 && std::abs(s->arrows[0].y + 0.9) < 1e-12);

    // Now action 2 (south) is best, with value 0.8: the next snapshot shows it.
    setQ(*r.graph, {0.1, 0.5, 0.8, 0.3});
    s = sampler.sample(*r.graph, *loop, /*settled=*/true);
    QVERIFY(s);
    QVERIFY(std::abs(s->values[100] - 0.8) < 1e-12);
    QCOMPARE(s->greedy_action[100], 2);
    QVERIFY(std::abs(s->arrows[37].dx) < 1e-12 && std::abs(s->arrows[37].dy + 0.07) < 1e-12);
  }
};

QTEST_MAIN(MazeSamplerTest)
#include "maze_sampler_test.moc"
