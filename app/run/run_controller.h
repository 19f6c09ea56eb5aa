// Runs a graph on its own thread for the app: run, pause, step one episode or one action,
// stop, and the speed (flat out, or simulated time at a multiple of real time). The engine thread
// and the GUI meet only here: commands go in through a mutex-guarded state, results come out as
// queued signals. A loaded graph is prepared (reset: BF allocations take seconds) on the engine
// thread too, so the window never waits for it.
#pragma once

#include <QObject>
#include <QString>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "engine/core/graph.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "engine/run/run_recorder.h"

namespace skygraph::app {

class RunController : public QObject {
  Q_OBJECT

 public:
  // Preparing: loaded, its modules being reset on the engine thread; Paused once ready.
  enum class State { Idle, Preparing, Running, Paused, Finished, Failed };

  explicit RunController(const NodeRegistry& registry, QObject* parent = nullptr);
  ~RunController() override;

  // Loads `graph` (the engine format) and prepares a run of up to `episodes` episodes, paused.
  // Returns the loader's problems as text, empty on success; the preparation goes on on the
  // engine thread (state Preparing), and a module that cannot reset is reported by
  // preparationFailed (state Failed). Run, step and inspect may be asked for meanwhile: they
  // happen once it is ready.
  QString load(const Json& graph, const QString& label, const QString& dir, std::uint64_t seed,
               long episodes);
  // The same for a graph the loader has built already (without problems).
  QString load(LoadResult loaded, const QString& label, std::uint64_t seed, long episodes);
  // Where the next loaded run records itself: a run directory like `skygraph-run`'s (same files,
  // so `skygraph-run resume` continues it and `learning_curves` plots it), made under `base`
  // when its first episode starts. Empty: runs are not recorded.
  void setRecordFolder(const QString& base) { record_base_ = base; }
  const QString& recordFolder() const { return record_base_; }
  void run();
  void pause();
  void stepEpisode();
  void stepAction();
  void stop();
  // Simulated seconds per wall-clock second: 1 is real time, 0.1 slow motion for a class,
  // 0 (or less) flat out.
  void setSpeed(double factor) {
    speed_.store(factor > 0 ? factor : 0.0);
    std::lock_guard lock(mutex_);
    updateAttention();
  }
  double speed() const { return speed_.load(); }

  State state() const { return state_.load(); }
  long episodesDone() const { return done_.load(); }
  bool loaded() const { return graph_ != nullptr; }

  // Runs `f` on the engine thread at the next safe point (between control steps), or at once
  // when no run is going on; how the app reads module state without racing the engine.
  void inspect(std::function<void(Graph&)> f);
  // A structure change from the canvas while the run goes on, applied at the next safe point.
  void post(StructureChange change);

  // Called on the engine thread at every safe point, and with `settled` true when a run stops
  // between episodes (paused, stepped, finished): the app samples what it draws there.
  using Sampler = std::function<void(Graph&, EpisodeLoop&, bool settled)>;
  void setSampler(Sampler sampler) { sampler_ = std::move(sampler); }
  // Has the sampler look at the graph as it stands, settled: a run just loaded shows its
  // start (the maze, the robot) before the first episode.
  void sampleSettled();

 signals:
  void episodeFinished(long episode, double total_return, long steps, long actions,
                       double sim_time, double wall_time);
  void graphEvent(const QString& json);
  void failed(const QString& message);
  // The loaded graph cannot start: a module's reset failed ("module 'id': why").
  void preparationFailed(const QString& message);
  void stateChanged(skygraph::app::RunController::State state);
  // The run records itself in `dir` (emitted once its files are there).
  void recording(const QString& dir);
  // Recording stopped (or could not start); the run itself goes on.
  void recordingFailed(const QString& message);

 private:
  enum class Mode { Pause, Run, Episode, Action };
  void threadMain();
  // Engine thread, first thing: resets the loaded graph; false when it failed or was stopped.
  bool prepare();
  void safePoint();
  void setState(State s);
  void waitWhilePaused(std::unique_lock<std::mutex>& lock);
  void updateAttention();  // with mutex_ held
  // Engine thread, with `lock` on mutex_ held (let go while it draws); whether it sampled.
  bool serviceSettleRequest(std::unique_lock<std::mutex>& lock);
  // Engine thread. Before the first episode: the run starts from the state `skygraph-run` would
  // start from (seeded, reset) and, when recording, makes its run directory.
  void beginRun();
  // After an episode: its row, and a checkpoint when one is due (or `force`, between episodes).
  void record(const EpisodeResult& r, double wall);
  void checkpoint(bool force);
  void stopRecording(const std::string& why);

  const NodeRegistry& registry_;
  std::unique_ptr<Graph> graph_;
  EpisodeLoop* loop_ = nullptr;
  std::unique_ptr<GraphListener> listener_;
  Json frozen_;          // the graph as loaded, composites expanded: the run's graph.json
  QString label_;        // the graph's file, or "untitled"
  std::string name_;     // the graph's name
  std::uint64_t seed_ = 1;
  bool begun_ = false;   // beginRun() ran for this load
  QString record_base_;
  std::string run_record_base_;  // record_base_ when the run was loaded
  std::unique_ptr<RunRecorder> recorder_;  // engine thread only while the thread runs
  double last_checkpoint_wall_ = 0;
  double checkpoint_cost_ = 0;
  long target_ = 0;
  std::atomic<long> done_{0};
  std::atomic<State> state_{State::Idle};
  std::atomic<double> speed_{0.0};
  // Bumped by every stop: what an ended run had queued for the GUI thread is dropped there, so
  // no episode or event of the last graph reaches the views of the next.
  std::atomic<int> generation_{0};
  template <class F>
  void deliver(F&& f);
  std::atomic<bool> attention_{true};  // whether a safe point must take the lock
  std::atomic<bool> cancel_{false};     // stop() asks a preparation on the engine thread to give up
  Sampler sampler_;

  std::mutex mutex_;
  std::condition_variable wake_;
  Mode mode_ = Mode::Pause;
  bool quit_ = false;
  bool settle_request_ = false;
  bool sampling_ = false;  // the engine thread reads the graph without holding mutex_
  long action_mark_ = 0;
  bool in_episode_ = false;  // guarded by mutex_ where it matters: read while the engine waits
  std::vector<std::function<void(Graph&)>> inspections_;
  std::thread thread_;
  double episode_wall_start_ = 0;
  double run_wall_start_ = 0;
};

}  // namespace skygraph::app
