// The run loop as a node: episodes made of control steps, announced through signals.
// Actions are other modules' cycles (a DCOB action lasts many control steps); they report each
// action start to `action` so the episode can count them. An environment or a task ends an
// episode through `end_episode`; the loop itself ends it at max_time or max_steps.
#pragma once

#include <atomic>
#include <functional>

#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

class EpisodeLoop final : public Module {
 public:
  static NodeInfo info() {
    return {"EpisodeLoop", "core",
            "Drives the run: each episode emits episode_start, then control_step every dt until a "
            "module sends end_episode or max_time / max_steps is reached, then episode_end. Sums "
            "the rewards sent to `reward` into the episode's return. A graph has exactly one."};
  }

  EpisodeResult runEpisode(long episode);
  // Ends the episode in progress at the next safe point (the second Ctrl-C of a run).
  void requestStop() { stop_.store(true); }
  void clearStop() { stop_.store(false); }
  // Called at every safe point, at the start of an episode and after each control step: where a viewer pauses, steps one
  // action at a time, or slows a run to real time. Empty for headless runs.
  void setSafePointHook(std::function<void()> hook) { hook_ = std::move(hook); }
  long stepsDone() const { return steps_; }
  long actionsDone() const { return actions_; }

  Param<double> dt{this, "dt", 0.01, "Length of a control step.", {.min = 1e-9, .unit = "s"}};
  Param<double> max_time{this, "max_time", 0.0,
                         "Ends an episode once this much simulated time has passed; 0: no limit.",
                         {.min = 0, .unit = "s"}};
  Param<int> max_steps{this, "max_steps", 100000,
                       "Ends an episode after this many control steps; 0: no limit.", {.min = 0}};

  Signal<EpisodeInfo> episode_prepare{
      this, "episode_prepare",
      "Before an episode begins: structure changes posted here (LS fusion's choice of the "
      "behavior module) are made before episode_start."};
  Signal<EpisodeInfo> episode_start{this, "episode_start", "An episode begins."};
  Signal<StepInfo> control_step{this, "control_step", "One control step of length dt."};
  Signal<EpisodeResult> episode_end{this, "episode_end", "The episode ended, with its result."};
  Slot<double> reward{this, "reward", handler<&EpisodeLoop::onReward>, "A reward, added to the return."};
  Slot<EpisodeEnd> end_episode{this, "end_episode", handler<&EpisodeLoop::onEndEpisode>,
                               "Ends the episode after the current control step."};
  Slot<Trigger> action{this, "action", handler<&EpisodeLoop::onAction>,
                       "Counts an action (link the signal that starts each action)."};
  OutPort<double> time{this, "time", &time_, "Simulated time since the episode started (s)."};
  OutPort<int> episode{this, "episode", &episode_, "The current episode number, from 0."};
  OutPort<double> episode_return{this, "return", &return_, "The return so far in this episode."};

  std::vector<ConfigProblem> configure() override;

 private:
  void onReward(const double& r) { return_ += r; }
  void onEndEpisode(const EpisodeEnd& e) {
    if (end_reason_.empty()) end_reason_ = e.reason.empty() ? "finished" : e.reason;
  }
  void onAction() { ++actions_; }

  double time_ = 0;
  int episode_ = 0;
  double return_ = 0;
  long actions_ = 0;
  std::string end_reason_;
  long steps_ = 0;
  std::atomic<bool> stop_{false};
  std::function<void()> hook_;
};

}  // namespace skygraph
