// The run loop's event order, its ends, and structure changes applied at its safe points.
#include <gtest/gtest.h>

#include "engine/core/graph.h"
#include "engine/run/episode_loop.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// Records every event of the loop it hears, and can end the episode or change the graph.
class Recorder final : public Module {
 public:
  static NodeInfo info() { return {"TestRecorder", "test", "Records loop events."}; }
  Slot<EpisodeInfo> start{this, "start", handler<&Recorder::onStart>, "."};
  Slot<StepInfo> step{this, "step", handler<&Recorder::onStep>, "."};
  Slot<EpisodeResult> end{this, "end", handler<&Recorder::onEnd>, "."};
  Signal<EpisodeEnd> finish{this, "finish", "."};
  Signal<double> reward{this, "reward", "."};
  Signal<Trigger> act{this, "act", "."};

  std::vector<std::string> log;
  long finish_at_step = -1;
  std::function<void(const StepInfo&)> on_step;
  std::function<void(const EpisodeInfo&)> on_start;

 private:
  void onStart(const EpisodeInfo& e) {
    log.push_back("start " + std::to_string(e.episode));
    if (on_start) on_start(e);
  }
  void onStep(const StepInfo& s) {
    log.push_back("step " + std::to_string(s.step) + " t=" + std::to_string(s.time));
    reward.emit(0.5);
    if (s.step % 2 == 0) act.emit();
    if (on_step) on_step(s);
    if (s.step == finish_at_step) finish.emit({"goal"});
  }
  void onEnd(const EpisodeResult& r) {
    log.push_back("end " + r.end_reason + " steps=" + std::to_string(r.steps));
  }
};

struct LoopTest : ::testing::Test {
  NodeRegistry reg;
  std::unique_ptr<Graph> g;
  EpisodeLoop* loop = nullptr;
  Recorder* rec = nullptr;
  std::vector<Json> events;

  struct Listener : GraphListener {
    std::vector<Json>* out;
    void onGraphEvent(const Json& e) override { out->push_back(e); }
  } listener;

  void SetUp() override {
    registerAllNodes(reg);
    reg.add<Recorder>();
    g = std::make_unique<Graph>(reg, 1);
    loop = static_cast<EpisodeLoop*>(&g->add(reg.create("EpisodeLoop"), "loop"));
    rec = static_cast<Recorder*>(&g->add(reg.create("TestRecorder"), "rec"));
    for (auto [f, t] : {std::pair{"loop.episode_start", "rec.start"}, {"loop.control_step", "rec.step"},
                        {"loop.episode_end", "rec.end"}, {"rec.finish", "loop.end_episode"},
                        {"rec.reward", "loop.reward"}, {"rec.act", "loop.action"}})
      ASSERT_EQ(g->connect(f, t), std::nullopt) << f << " -> " << t;
    listener.out = &events;
    g->addListener(&listener);
  }
};

TEST_F(LoopTest, EpisodeIsStartThenStepsThenEnd) {
  ASSERT_EQ(loop->dt.set(Json(0.5)), std::nullopt);
  rec->finish_at_step = 2;
  const EpisodeResult r = loop->runEpisode(7);
  EXPECT_EQ(rec->log, (std::vector<std::string>{"start 7", "step 0 t=0.000000", "step 1 t=0.500000",
                                                "step 2 t=1.000000", "end goal steps=3"}));
  EXPECT_EQ(r.episode, 7);
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(r.actions, 2);  // steps 0 and 2 started actions
  EXPECT_DOUBLE_EQ(r.total_return, 1.5);
  EXPECT_DOUBLE_EQ(r.sim_time, 1.5);
  EXPECT_EQ(r.end_reason, "goal");
}

// Each episode's return, actions and steps are its own: the second of two equal episodes
// reports what the first did, not their sum.
TEST_F(LoopTest, EachEpisodeCountsItsReturnActionsAndStepsAfresh) {
  ASSERT_EQ(loop->dt.set(Json(0.5)), std::nullopt);
  rec->finish_at_step = 2;
  const EpisodeResult first = loop->runEpisode(0);
  const EpisodeResult second = loop->runEpisode(1);
  for (const EpisodeResult& r : {first, second}) {
    EXPECT_DOUBLE_EQ(r.total_return, 1.5);
    EXPECT_EQ(r.actions, 2);
    EXPECT_EQ(r.steps, 3);
    EXPECT_DOUBLE_EQ(r.sim_time, 1.5);
  }
}

TEST_F(LoopTest, MaxTimeAndMaxStepsEndTheEpisode) {
  ASSERT_EQ(loop->dt.set(Json(0.01)), std::nullopt);
  ASSERT_EQ(loop->max_time.set(Json(12.0)), std::nullopt);
  EpisodeResult r = loop->runEpisode(0);
  EXPECT_EQ(r.end_reason, "max_time");
  EXPECT_EQ(r.steps, 1200);  // time from the step count: no drift from summing 0.01
  EXPECT_DOUBLE_EQ(r.sim_time, 12.0);
  ASSERT_EQ(loop->max_time.set(Json(0.0)), std::nullopt);
  ASSERT_EQ(loop->max_steps.set(Json(5)), std::nullopt);
  r = loop->runEpisode(1);
  EXPECT_EQ(r.end_reason, "max_steps");
  EXPECT_EQ(r.steps, 5);
}

TEST_F(LoopTest, NoLimitAtAllIsAConfigureProblem) {
  ASSERT_EQ(loop->max_steps.set(Json(0)), std::nullopt);
  auto problems = loop->configure();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].param, "max_steps");
}

TEST_F(LoopTest, StructureChangesWaitForTheNextSafePointAndArePublished) {
  rec->finish_at_step = 3;
  bool posted = false;
  rec->on_step = [&](const StepInfo& s) {
    if (s.step != 1 || posted) return;
    posted = true;
    g->post(AddModule{"counter", "Counter", Json::object()});
    g->post(Connect{"loop.control_step", "counter.tick"});
    // Not applied while the signal is being delivered:
    EXPECT_EQ(g->find("counter"), nullptr);
  };
  loop->runEpisode(0);
  Module* c = g->find("counter");
  ASSERT_NE(c, nullptr);
  // Linked after step 1, so it heard steps 2 and 3.
  EXPECT_EQ(static_cast<OutPort<int>*>(c->port("count"))->get(), 2);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[0]["type"], "add_module");
  EXPECT_EQ(events[0]["id"], "counter");
  EXPECT_EQ(events[0]["episode"], 0);
  EXPECT_EQ(events[0]["step"], 2);
  EXPECT_EQ(events[1]["type"], "connect");
  EXPECT_FALSE(events[1].contains("refused"));
}

// What LS fusion does: at episode_prepare it posts a module and its link to episode_start; the
// loop makes them before the episode begins, so the new module hears this episode's start.
TEST_F(LoopTest, ChangesPostedAtEpisodePrepareAreMadeBeforeTheEpisodeStarts) {
  rec->finish_at_step = 1;
  ASSERT_EQ(g->connect("loop.episode_prepare", "rec.start"), std::nullopt);
  rec->log.clear();
  bool posted = false;
  // The recorder's start slot now hears episode_prepare first: post from there.
  auto* r = rec;
  r->on_start = [&](const EpisodeInfo&) {
    if (posted) return;
    posted = true;
    g->post(AddModule{"late", "TestRecorder", Json::object()});
    g->post(Connect{"loop.episode_start", "late.start"});
  };
  loop->runEpisode(0);
  auto* late = dynamic_cast<Recorder*>(g->find("late"));
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(late->log, (std::vector<std::string>{"start 0"}));
  // The recorder heard the prepare, then the start.
  EXPECT_EQ(r->log[0], "start 0");
  EXPECT_EQ(r->log[1], "start 0");
}

TEST_F(LoopTest, BadStructureChangeIsRefusedWithAReasonAndChangesNothing) {
  g->post(AddModule{"x", "NoSuchType", Json::object()});
  g->post(AddModule{"q", "TabularQ", {{"alpha", 3.0}, {"states", 4}}});
  g->post(AddModule{"q2", "TabularQ", Json::object()});
  g->post(Connect{"loop.time", "rec.step"});
  g->post(RemoveModule{"ghost"});
  g->applyPending();
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0]["refused"], "unknown node type 'NoSuchType'");
  EXPECT_EQ(events[1]["refused"],
            "node 'q': parameter 'alpha': 3 is out of range: must be in [0, 1]");
  EXPECT_EQ(events[2]["refused"], "node 'q2': missing required parameter 'states'");
  EXPECT_NE(events[3]["refused"].get<std::string>().find("not to a slot"), std::string::npos);
  EXPECT_EQ(events[4]["refused"], "no node 'ghost' to remove");
  EXPECT_EQ(g->modules().size(), 2u);
}

TEST_F(LoopTest, RemovingAModuleWhileRunningUnlinksIt) {
  g->post(AddModule{"counter", "Counter", Json::object()});
  g->post(Connect{"loop.control_step", "counter.tick"});
  g->applyPending();
  rec->finish_at_step = 4;
  rec->on_step = [&](const StepInfo& s) {
    if (s.step == 1) g->post(RemoveModule{"counter"});
  };
  loop->runEpisode(0);
  EXPECT_EQ(g->find("counter"), nullptr);
  for (const Link& l : g->links()) EXPECT_NE(l.to->owner().id(), "counter");
}

// The canvas deleting the loop while it runs (the monkey found it: a use after free in
// runEpisode) is refused, and the episode goes on to its end.
TEST_F(LoopTest, TheRunningLoopCannotBeRemoved) {
  rec->finish_at_step = 4;
  rec->on_step = [&](const StepInfo& s) {
    if (s.step == 1) g->post(RemoveModule{"loop"});
  };
  const EpisodeResult r = loop->runEpisode(0);
  EXPECT_EQ(r.steps, 5) << "steps 0 to 4, as without the request";
  EXPECT_EQ(g->find("loop"), loop);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back()["refused"],
            "'loop' is running the graph: it cannot be removed while the run goes on (stop the "
            "run first)");
}

}  // namespace
}  // namespace skygraph
