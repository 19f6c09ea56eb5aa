// Probes read numeric out-ports at the engine's safe points. Their time axis runs on over the
// episodes: a sample read at time t of episode e stands at t plus the simulated time of the
// episodes before e, which the loop's own results give independently.
#include "app/run/probes.h"

#include <QTest>
#include <chrono>
#include <set>
#include <thread>

#include "engine/file/graph_file.h"
#include "nodes/register_all.h"

using namespace skygraph;
using namespace skygraph::app;

class ProbesTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void onlyNumericOutPortsCanBeProbed() {
    LoadResult r = loadGraphFile(SKYGRAPH_SOURCE_DIR "/graphs/maze2d/dcob.json", registry_);
    QVERIFY(r.ok());
    Probes p;
    QVERIFY(p.add(*r.graph, "loop.time"));            // real
    QVERIFY(p.add(*r.graph, "bf.size"));              // int
    QVERIFY(p.add(*r.graph, "loop.time"));            // once only
    QVERIFY(!p.add(*r.graph, "maze.state"));          // a vector
    QVERIFY(!p.add(*r.graph, "loop.episode_start"));  // a signal
    QVERIFY(!p.add(*r.graph, "learner.features"));    // an in-port
    QVERIFY(!p.add(*r.graph, "nobody.time"));
    QCOMPARE(p.labels(), (std::vector<std::string>{"loop.time", "bf.size"}));
    p.clear();
    QVERIFY(p.labels().empty());
  }

  void samplesStandOnTheRunsTimeAxisAndCarryTheValues() {
    LoadResult r = loadGraphFile(SKYGRAPH_SOURCE_DIR "/graphs/maze2d/dcob.json", registry_);
    QVERIFY(r.ok());
    r.graph->resetAll();
    auto* loop = static_cast<EpisodeLoop*>(r.graph->find("loop"));
    Probes p;
    QVERIFY(p.add(*r.graph, "loop.time"));
    QVERIFY(p.add(*r.graph, "bf.size"));
    struct Read {
      long episode;
      ProbeSample time, size;
    };
    std::vector<Read> reads;
    long episode = 0;
    loop->setSafePointHook([&] {
      // Samples are rate-limited to one per 20 ms of wall time: slow the loop so some pass.
      std::this_thread::sleep_for(std::chrono::microseconds(300));
      const auto s = p.sample(*r.graph, *loop);
      if (s.empty()) return;
      QCOMPARE(s.size(), size_t(2));
      reads.push_back({episode, s[0], s[1]});
    });
    std::vector<double> before = {0};  // simulated time of the episodes before episode e
    for (episode = 0; episode < 3; ++episode)
      before.push_back(before.back() + loop->runEpisode(episode).sim_time);
    QVERIFY(reads.size() > 3);
    std::set<long> episodes_read;
    for (const Read& x : reads) {
      episodes_read.insert(x.episode);
      QCOMPARE(x.time.label, QString("loop.time"));
      QCOMPARE(x.size.label, QString("bf.size"));
      QCOMPARE(x.size.value, 64.0);  // the 8 x 8 grid
      // loop.time is the time within the episode: the axis adds the episodes before it.
      QVERIFY(std::abs(x.time.time - (before[static_cast<size_t>(x.episode)] + x.time.value)) <
              1e-9);
      QVERIFY(x.time.value >= 0 && x.time.value <= before[static_cast<size_t>(x.episode) + 1] -
                                                       before[static_cast<size_t>(x.episode)] +
                                                       1e-9);
      QCOMPARE(x.size.time, x.time.time);
    }
    QVERIFY2(episodes_read.size() >= 2, "samples from more than one episode");
  }
};

QTEST_MAIN(ProbesTest)
#include "probes_test.moc"
