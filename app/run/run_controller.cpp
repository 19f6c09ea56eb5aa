#include "app/run/run_controller.h"

#include <chrono>

#include "app/run/vector_state.h"
#include "engine/core/cancel_check.h"
#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/runner.h"

namespace skygraph::app {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Forwards the graph's events (structure changes, warnings) to the GUI thread.
class Forwarder final : public GraphListener {
 public:
  explicit Forwarder(std::function<void(QString)> send) : send_(std::move(send)) {}
  void onGraphEvent(const Json& e) override { send_(QString::fromStdString(e.dump())); }

 private:
  std::function<void(QString)> send_;
};

}  // namespace

template <class F>
void RunController::deliver(F&& f) {
  QMetaObject::invokeMethod(
      this,
      [this, gen = generation_.load(), f = std::forward<F>(f)] {
        if (gen == generation_.load()) f();
      },
      Qt::QueuedConnection);
}

RunController::RunController(const NodeRegistry& registry, QObject* parent)
    : QObject(parent), registry_(registry) {
  qRegisterMetaType<skygraph::app::RunController::State>("skygraph::app::RunController::State");
}

RunController::~RunController() { stop(); }

QString RunController::load(const Json& graph, const QString& label, const QString& dir,
                            std::uint64_t seed, long episodes) {
  stop();
  LoadOptions lo;
  lo.seed = seed;
  LoadResult r = loadGraphText(graph.dump(), label.toStdString(), dir.toStdString(), registry_, lo);
  if (!r.ok()) return QString::fromStdString(formatProblems(r.problems));
  return load(std::move(r), label, seed, episodes);
}

QString RunController::load(LoadResult r, const QString& label, std::uint64_t seed,
                            long episodes) {
  stop();
  if (!r.ok()) return QString::fromStdString(formatProblems(r.problems));
  r.graph->reseed(seed);
  EpisodeLoop* loop = nullptr;
  for (const auto& m : r.graph->modules())
    if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
  graph_ = std::move(r.graph);
  loop_ = loop;
  frozen_ = std::move(r.frozen);
  label_ = label;
  name_ = r.name;
  seed_ = seed;
  begun_ = false;
  // The folder as set now: the engine thread reads it, the menu may change it meanwhile.
  run_record_base_ = record_base_.toStdString();
  listener_ = std::make_unique<Forwarder>(
      [this](QString text) { deliver([this, text] { Q_EMIT graphEvent(text); }); });
  graph_->addListener(listener_.get());
  loop_->setSafePointHook([this] { safePoint(); });
  target_ = episodes;
  done_ = 0;
  mode_ = Mode::Pause;
  quit_ = false;
  settle_request_ = false;
  updateAttention();
  run_wall_start_ = now();
  cancel_.store(false);
  setState(State::Preparing);
  thread_ = std::thread([this] { threadMain(); });
  return {};
}

bool RunController::prepare() {
  QString why;
  try {
    graph_->resetAll();
    return true;
  } catch (const RunFailure& f) {
    why = QString("module '%1': %2").arg(QString::fromStdString(f.moduleId()), f.what());
  }
  std::unique_lock lock(mutex_);
  if (quit_) return false;  // stopped while preparing: the failure is the cancellation
  // The reason first: a listener to the state finds it given when Failed arrives.
  deliver([this, why] { Q_EMIT preparationFailed(why); });
  setState(State::Failed);
  while (!quit_) wake_.wait(lock);
  return false;
}

void RunController::setState(State s) {
  if (state_.exchange(s) == s) return;
  deliver([this, s] { Q_EMIT stateChanged(s); });
}

void RunController::run() {
  std::lock_guard lock(mutex_);
  mode_ = Mode::Run;
  updateAttention();
  wake_.notify_all();
}

void RunController::pause() {
  std::lock_guard lock(mutex_);
  mode_ = Mode::Pause;
  updateAttention();
}

void RunController::stepEpisode() {
  std::lock_guard lock(mutex_);
  mode_ = Mode::Episode;
  updateAttention();
  wake_.notify_all();
}

void RunController::stepAction() {
  std::lock_guard lock(mutex_);
  mode_ = Mode::Action;
  // Between episodes the next one starts counting from 0.
  action_mark_ = loop_ && in_episode_ ? loop_->actionsDone() : 0;
  updateAttention();
  wake_.notify_all();
}

void RunController::stop() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    updateAttention();
    if (loop_) loop_->requestStop();
    cancel_.store(true);  // a preparation gives up within milliseconds
    wake_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  {
    // Asked of this graph while it was preparing and never served: not for the next one.
    std::lock_guard lock(mutex_);
    inspections_.clear();
  }
  recorder_.reset();  // before the graph it listens to
  ++generation_;
  if (graph_ && listener_) graph_->removeListener(listener_.get());
  graph_.reset();
  loop_ = nullptr;
  if (state_.load() != State::Failed) setState(State::Idle);
}

void RunController::inspect(std::function<void(Graph&)> f) {
  std::unique_lock lock(mutex_);
  if (!graph_) return;
  const State now_state = state_.load();
  if (!thread_.joinable() ||
      (now_state != State::Running && now_state != State::Preparing && !sampling_)) {
    // The engine thread waits in waitWhilePaused() with the mutex released; holding it here
    // keeps it waiting while we read.
    f(*graph_);
    return;
  }
  inspections_.push_back(std::move(f));
  updateAttention();
  wake_.notify_all();  // a paused engine thread serves it when it is done sampling
}

void RunController::sampleSettled() {
  // On the engine thread, whose renderer context the robot's frames need: it draws when it
  // next waits (paused or finished), or at its next safe point while it runs.
  std::lock_guard lock(mutex_);
  if (!graph_) return;
  settle_request_ = true;
  updateAttention();
  wake_.notify_all();
}

bool RunController::serviceSettleRequest(std::unique_lock<std::mutex>& lock) {
  if (!settle_request_) return false;
  settle_request_ = false;
  if (!sampler_ || !loop_) return false;
  // Drawing the robot takes long (the first frame makes the renderer: hundreds of ms), so the
  // lock is let go meanwhile and the GUI's calls do not wait for it; inspect() queues while the
  // graph is being read here.
  sampling_ = true;
  lock.unlock();
  sampler_(*graph_, *loop_, true);
  lock.lock();
  sampling_ = false;
  return true;
}

void RunController::post(StructureChange change) {
  if (graph_) graph_->post(std::move(change));
}

void RunController::waitWhilePaused(std::unique_lock<std::mutex>& lock) {
  while (!quit_ && mode_ == Mode::Pause) {
    setState(State::Paused);
    for (auto& f : inspections_) f(*graph_);
    inspections_.clear();
    // Sampled without the lock: what was asked meanwhile is looked at before waiting.
    if (serviceSettleRequest(lock)) continue;
    wake_.wait(lock);
  }
  if (!quit_) setState(State::Running);
}

void RunController::updateAttention() {
  attention_.store(quit_ || mode_ != Mode::Run || !inspections_.empty() || settle_request_ ||
                   speed_.load() > 0);
}

void RunController::safePoint() {
  // Flat out with nothing asked of it, the engine thread passes a safe point without the lock.
  if (!attention_.load(std::memory_order_relaxed)) {
    if (sampler_) sampler_(*graph_, *loop_, false);
    return;
  }
  std::unique_lock lock(mutex_);
  if (quit_) return;
  for (auto& f : inspections_) f(*graph_);
  inspections_.clear();
  settle_request_ = false;  // the frame below is of this moment
  updateAttention();
  if (sampler_) sampler_(*graph_, *loop_, false);
  if (mode_ == Mode::Action && loop_->actionsDone() > action_mark_) mode_ = Mode::Pause;
  waitWhilePaused(lock);
  const double speed = speed_.load();
  if (speed > 0 && !quit_) {
    // Simulated time of this episode keeps pace with the wall clock, times the speed.
    const double scale = 1.0 / speed;
    const double due = episode_wall_start_ + scale * loop_->stepsDone() * loop_->dt();
    lock.unlock();
    const double wait = due - now();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait, 0.5)));
    if (wait > 0.5) episode_wall_start_ = now() - scale * loop_->stepsDone() * loop_->dt();
  }
}

void RunController::threadMain() {
  clearUpperVectorState();
  setCancelCheck([this] { return cancel_.load(); });
  if (!prepare()) return;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      waitWhilePaused(lock);
      if (quit_) {
        // Stopped between episodes: the state is whole, so the run can go on from here.
        lock.unlock();
        checkpoint(true);
        return;
      }
    }
    if (done_.load() >= target_) {
      checkpoint(true);
      setState(State::Finished);
      std::unique_lock lock(mutex_);
      mode_ = Mode::Pause;
      while (!quit_) {
        for (auto& f : inspections_) f(*graph_);
        inspections_.clear();
        if (serviceSettleRequest(lock)) continue;
        wake_.wait(lock);
      }
      return;
    }
    episode_wall_start_ = now();
    EpisodeResult r;
    try {
      if (!begun_) {
        beginRun();
        episode_wall_start_ = now();
      }
      in_episode_ = true;
      r = loop_->runEpisode(done_.load());
      in_episode_ = false;
    } catch (const RunFailure& f) {
      in_episode_ = false;
      if (cancel_.load()) return;  // stopped in beginRun()'s reset: nothing failed
      const QString msg = QString("episode %1: module '%2': %3")
                              .arg(done_.load())
                              .arg(QString::fromStdString(f.moduleId()), f.what());
      setState(State::Failed);
      if (recorder_) {
        recorder_->appendEvent(Json({{"type", "failure"}, {"module", f.moduleId()},
                                     {"message", f.what()}, {"episode", done_.load()}}));
        recorder_->syncEvents();
      }
      deliver([this, msg] { Q_EMIT failed(msg); });
      std::unique_lock lock(mutex_);
      while (!quit_) wake_.wait(lock);
      return;
    }
    if (r.end_reason == "stopped") return;
    const long ep = done_.fetch_add(1);
    const double wall = now() - run_wall_start_;
    record(r, wall);
    deliver([this, ep, r, wall] {
      Q_EMIT episodeFinished(ep, r.total_return, r.steps, r.actions, r.sim_time, wall);
    });
    std::unique_lock lock(mutex_);
    if (mode_ == Mode::Episode || mode_ == Mode::Action) mode_ = Mode::Pause;
    updateAttention();
    if (mode_ == Mode::Pause && done_.load() < target_) {
      // Paused between episodes: where a class often stops for good, so a checkpoint.
      lock.unlock();
      checkpoint(true);
      lock.lock();
    }
    if (sampler_ && (mode_ == Mode::Pause || done_.load() >= target_)) sampler_(*graph_, *loop_, true);
  }
}

void RunController::beginRun() {
  begun_ = true;
  run_wall_start_ = now();
  // As `skygraph-run run` starts (seeded, then reset, with the run directory set), so the app's
  // run of a graph and seed has the episodes of the headless run of the same graph and seed.
  if (!run_record_base_.empty()) {
    const std::filesystem::path source = label_.toStdString();
    const std::string stem = label_ == "untitled" ? std::string("untitled") : source.stem().string();
    std::string error;
    std::unique_ptr<RunDirectory> dir;
    for (int attempt = 0; attempt < 8 && !dir; ++attempt) {
      const std::filesystem::path p = defaultRunDir(run_record_base_, stem);
      dir = RunDirectory::forNewRun(p, error);
      // Another window took the same name in the same second: the next name is free.
      if (!dir && !std::filesystem::exists(p / "run.lock")) break;
    }
    if (dir) {
      auto rec = std::make_unique<RunRecorder>(std::move(dir));
      const std::string graph_arg =
          label_ == "untitled" ? (rec->path() / "graph.json").string() : source.string();
      const Json run = {{"skygraph_version", skygraphVersion()},
                        {"graph", label_.toStdString()},
                        {"name", name_},
                        {"seed", seed_},
                        {"episodes", target_},
                        {"checkpoint_every", 0},
                        {"keep_checkpoints", 3},
                        {"sets", Json::object()},
                        {"arguments", {"run", graph_arg, "--seed", std::to_string(seed_),
                                       "--episodes", std::to_string(target_), "--out",
                                       rec->path().string()}},
                        {"recorded_by", "skygraph (the app)"},
                        {"host", runHostName()},
                        {"started", isoTimeNow()}};
      error = rec->beginNew(frozen_, run);
      if (error.empty()) {
        rec->attach(*graph_, seed_);
        graph_->setRunDirectory(rec->path());
        recorder_ = std::move(rec);
      }
    }
    if (!error.empty())
      deliver([this, msg = QString::fromStdString(error)] {
        Q_EMIT recordingFailed(tr("This run is not recorded: %1").arg(msg));
      });
  }
  graph_->reseed(seed_);
  try {
    graph_->resetAll();
  } catch (const RunFailure& f) {
    stopRecording(std::string("module '") + f.moduleId() + "': " + f.what());
    throw;
  }
  if (!recorder_) return;
  recorder_->appendEvent(Json({{"type", "run_start"}, {"seed", seed_}, {"episodes", target_}}));
  // From the first checkpoint on, `skygraph-run resume` can continue the run.
  checkpoint(true);
  if (recorder_)
    deliver([this, dir = QString::fromStdString(recorder_->path().string())] {
      Q_EMIT recording(dir);
    });
}

void RunController::record(const EpisodeResult& r, double wall) {
  if (!recorder_) return;
  if (const std::string e = recorder_->appendEpisode(r, wall); !e.empty()) return stopRecording(e);
  // The last episode's checkpoint before its row reaches the window, so that the run reads as
  // finished there once its files are whole.
  checkpoint(done_.load() >= target_);
}

void RunController::checkpoint(bool force) {
  if (!recorder_) return;
  const long done = done_.load();
  if (force && done == recorder_->lastCheckpoint() && done > 0) return;  // nothing new
  // Checkpoints cost at most about 5% of the run: one after an episode once twenty times its
  // cost has passed, and at least a second apart.
  const double t0 = now();
  if (!force && t0 - last_checkpoint_wall_ < std::max(1.0, 20 * checkpoint_cost_)) return;
  if (const std::string e = recorder_->writeCheckpoint(recorder_->checkpoint(done, now() - run_wall_start_));
      !e.empty())
    return stopRecording(e);
  last_checkpoint_wall_ = now();
  checkpoint_cost_ = last_checkpoint_wall_ - t0;
}

void RunController::stopRecording(const std::string& why) {
  if (!recorder_) return;
  const QString dir = QString::fromStdString(recorder_->path().string());
  const long last = recorder_->lastCheckpoint();
  graph_->setRunDirectory({});
  recorder_.reset();
  deliver([this, dir, last, msg = QString::fromStdString(why)] {
    Q_EMIT recordingFailed(tr("Recording stopped: %1. The run goes on unrecorded; %2 keeps "
                              "every row written, and `skygraph-run resume` continues it from "
                              "episode %3.")
                               .arg(msg, dir)
                               .arg(last));
  });
}

}  // namespace skygraph::app
