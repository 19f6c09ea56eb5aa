// Draws the robot of a running graph for the robot view: when the graph has a module that is a
// render::SceneSource (the Humanoid), the sampler renders it with the OSMesa renderer on the
// engine thread and hands the picture to the GUI as a QImage through a queued signal.
//
// Throttle: during a run, at most `max_fps` frames per wall second, and never more than
// `max_share` of the engine thread's wall time spent rendering (after a frame that took c
// seconds the next one waits at least c * (1 / max_share - 1)); no frame while the view is
// hidden or has not shown the previous one yet. When the run settles (paused, stepped, done)
// the frame of that moment is always drawn. A flat-out run therefore slows by at most
// ~max_share, and by nothing while the view is hidden.
#pragma once

#include <QImage>
#include <QMetaType>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <vector>

#include "engine/core/graph.h"
#include "engine/run/episode_loop.h"

namespace skygraph::render {
class Renderer;
class SceneSource;
}  // namespace skygraph::render

namespace skygraph::app {

struct RobotFrame {
  QImage image;  // Format_RGBA8888, rows top to bottom
  double sim_time = 0;
  int episode = -1;
  bool settled = false;       // drawn where the run stopped, not while it went
  double render_seconds = 0;  // what this frame cost the engine thread
  double azimuth = 0, zoom = 1;  // the camera it was drawn with (the mouse may have moved since)
};

// What the view asks of the sampler; shared between the GUI thread (writes) and the engine
// thread (reads), hence atomics only.
struct RobotFrameRequest {
  std::atomic<int> width{640};
  std::atomic<int> height{480};
  // The view is on screen: draw frames while the run goes (settled frames are drawn regardless).
  std::atomic<bool> live{true};
  // Wall time (steady clock, s) at which a live frame was sent and not yet shown; 0 when none
  // is on its way. Frames do not pile up in the GUI's queue when it is slower than the engine.
  std::atomic<double> pending_since{0};
  // The camera the user turns and zooms with the mouse; it keeps following the robot.
  std::atomic<double> azimuth{-60.0};   // degrees about world z
  std::atomic<double> elevation{20.0};  // degrees above the ground
  std::atomic<double> zoom{1.0};        // times the scene's own view distance
};

class RobotSampler : public QObject {
  Q_OBJECT

 public:
  explicit RobotSampler(std::shared_ptr<RobotFrameRequest> request, double max_fps = 25.0,
                        double max_share = 0.1);
  ~RobotSampler() override;

  // Whether some module of `g` draws a scene (and so whether there is a robot to show).
  static bool hasSceneSource(const Graph& g);

  // Engine thread only (it renders there): at every safe point, `settled` when the run stopped
  // between episodes. Does nothing for a graph without a scene source.
  void sample(Graph& g, EpisodeLoop& loop, bool settled);

  // Totals so far, for measuring what the view costs a run. Read them once the run is over.
  long framesRendered() const { return frames_.load(); }
  double renderSeconds() const { return render_seconds_.load(); }

  static double wallClock();

 signals:
  void frameReady(const skygraph::app::RobotFrame& frame);
  // A frame could not be drawn (an unstable simulation's non-finite bodies, no OSMesa context).
  void renderFailed(const QString& message);

 private:
  void locate(Graph& g);
  bool draw(EpisodeLoop& loop, bool settled);

  std::shared_ptr<RobotFrameRequest> request_;
  double min_interval_;
  double share_factor_;  // 1 / max_share - 1
  bool located_ = false;
  std::vector<const render::SceneSource*> sources_;
  std::vector<const Module*> seen_;  // the graph's modules when the sources were found
  std::unique_ptr<render::Renderer> renderer_;  // made on the engine thread, on first use
  bool renderer_broken_ = false;
  double next_due_ = 0;
  int failed_episode_ = -2;  // one message per episode at most
  std::atomic<long> frames_{0};
  std::atomic<double> render_seconds_{0};
};

}  // namespace skygraph::app

Q_DECLARE_METATYPE(skygraph::app::RobotFrame)
