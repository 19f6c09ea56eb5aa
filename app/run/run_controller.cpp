#include "app/run/run_controller.h"

#include <chrono>

#include "app/run/vector_state.h"
#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"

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
  EpisodeLoop* loop = nullptr;
  for (const auto& m : r.graph->modules())
    if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
  try {
    r.graph->resetAll();
  } catch (const RunFailure& f) {
    return QString("module '%1': %2").arg(QString::fromStdString(f.moduleId()), f.what());
  }
  graph_ = std::move(r.graph);
  loop_ = loop;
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
  setState(State::Paused);
  thread_ = std::thread([this] { threadMain(); });
  return {};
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
    wake_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  ++generation_;
  if (graph_ && listener_) graph_->removeListener(listener_.get());
  graph_.reset();
  loop_ = nullptr;
  if (state_.load() != State::Failed) setState(State::Idle);
}

void RunController::inspect(std::function<void(Graph&)> f) {
  std::unique_lock lock(mutex_);
  if (!graph_) return;
  if (!thread_.joinable() || state_.load() != State::Running) {
    // The engine thread waits in waitWhilePaused() with the mutex released; holding it here
    // keeps it waiting while we read.
    f(*graph_);
    return;
  }
  inspections_.push_back(std::move(f));
  updateAttention();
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

void RunController::serviceSettleRequest() {
  if (!settle_request_) return;
  settle_request_ = false;
  if (sampler_ && loop_) sampler_(*graph_, *loop_, true);
}

void RunController::post(StructureChange change) {
  if (graph_) graph_->post(std::move(change));
}

void RunController::waitWhilePaused(std::unique_lock<std::mutex>& lock) {
  while (!quit_ && mode_ == Mode::Pause) {
    setState(State::Paused);
    for (auto& f : inspections_) f(*graph_);
    inspections_.clear();
    serviceSettleRequest();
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
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      waitWhilePaused(lock);
      if (quit_) return;
    }
    if (done_.load() >= target_) {
      setState(State::Finished);
      std::unique_lock lock(mutex_);
      mode_ = Mode::Pause;
      while (!quit_) {
        serviceSettleRequest();
        wake_.wait(lock);
      }
      return;
    }
    episode_wall_start_ = now();
    EpisodeResult r;
    try {
      in_episode_ = true;
      r = loop_->runEpisode(done_.load());
      in_episode_ = false;
    } catch (const RunFailure& f) {
      in_episode_ = false;
      const QString msg = QString("episode %1: module '%2': %3")
                              .arg(done_.load())
                              .arg(QString::fromStdString(f.moduleId()), f.what());
      setState(State::Failed);
      deliver([this, msg] { Q_EMIT failed(msg); });
      std::unique_lock lock(mutex_);
      while (!quit_) wake_.wait(lock);
      return;
    }
    if (r.end_reason == "stopped") return;
    const long ep = done_.fetch_add(1);
    const double wall = now() - run_wall_start_;
    deliver([this, ep, r, wall] {
      Q_EMIT episodeFinished(ep, r.total_return, r.steps, r.actions, r.sim_time, wall);
    });
    std::lock_guard lock(mutex_);
    if (mode_ == Mode::Episode || mode_ == Mode::Action) mode_ = Mode::Pause;
    updateAttention();
    if (sampler_ && (mode_ == Mode::Pause || done_.load() >= target_)) sampler_(*graph_, *loop_, true);
  }
}

}  // namespace skygraph::app
