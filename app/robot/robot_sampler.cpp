#include "app/robot/robot_sampler.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <exception>

#include "app/run/vector_state.h"
#include "sims/render/renderer.h"
#include "sims/render/scene_source.h"

namespace skygraph::app {

namespace {

// Sizes beyond this would make one software-rendered frame cost more than a whole run's budget.
constexpr int kMaxSide = 2048;

QImage toQImage(const render::Image& img) {
  QImage q(img.width, img.height, QImage::Format_RGBA8888);
  if (q.isNull()) return q;
  // Both run top to bottom (the renderer flips OpenGL's bottom-up rows already); a QImage row
  // may be padded, so copy row by row.
  const size_t row = static_cast<size_t>(img.width) * 4;
  for (int y = 0; y < img.height; ++y)
    std::memcpy(q.scanLine(y), img.rgba.data() + static_cast<size_t>(y) * row, row);
  return q;
}

}  // namespace

double RobotSampler::wallClock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

RobotSampler::RobotSampler(std::shared_ptr<RobotFrameRequest> request, double max_fps,
                           double max_share)
    : request_(std::move(request)),
      min_interval_(1.0 / std::max(max_fps, 1e-3)),
      share_factor_(1.0 / std::clamp(max_share, 1e-3, 1.0) - 1.0) {
  qRegisterMetaType<skygraph::app::RobotFrame>("skygraph::app::RobotFrame");
  // A frame of an earlier run that never arrived must not hold this run's frames back.
  request_->pending_since.store(0);
}

RobotSampler::~RobotSampler() = default;

bool RobotSampler::hasSceneSource(const Graph& g) {
  for (const auto& m : g.modules())
    if (dynamic_cast<const render::SceneSource*>(m.get())) return true;
  return false;
}

void RobotSampler::locate(Graph& g) {
  located_ = true;
  sources_.clear();
  seen_.clear();
  for (const auto& m : g.modules()) {
    seen_.push_back(m.get());
    if (auto* s = dynamic_cast<const render::SceneSource*>(m.get())) sources_.push_back(s);
  }
}

void RobotSampler::sample(Graph& g, EpisodeLoop& loop, bool settled) {
  // The canvas may add or remove modules during a run: find the sources again when the
  // modules are not the ones seen last (a few pointer compares per safe point).
  const auto& modules = g.modules();
  bool same = located_ && modules.size() == seen_.size();
  for (size_t i = 0; same && i < modules.size(); ++i) same = modules[i].get() == seen_[i];
  if (!same) locate(g);
  if (sources_.empty() || renderer_broken_) return;
  if (!settled) {
    // The cheap tests first: this runs after every control step of a flat-out run.
    if (!request_->live.load(std::memory_order_relaxed)) return;
    const double now = wallClock();
    if (now < next_due_) return;
    const double pending = request_->pending_since.load(std::memory_order_relaxed);
    if (pending > 0 && now - pending < 1.0) return;  // the GUI has not shown the last one yet
  }
  draw(loop, settled);
}

bool RobotSampler::draw(EpisodeLoop& loop, bool settled) {
  const double t0 = wallClock();
  RobotFrame f;
  f.sim_time = loop.time.get();
  f.episode = loop.episode.get();
  f.settled = settled;
  try {
    const int w = std::clamp(request_->width.load(), 1, kMaxSide);
    const int h = std::clamp(request_->height.load(), 1, kMaxSide);
    if (!renderer_ || renderer_->width() != w || renderer_->height() != h) {
      renderer_.reset();
      renderer_ = std::make_unique<render::Renderer>(w, h);
    }
    render::Scene scene;
    for (const render::SceneSource* s : sources_) s->appendScene(scene);
    render::Camera camera;
    camera.distance = scene.view_distance * request_->zoom.load();
    camera.azimuth = request_->azimuth.load();
    camera.elevation = request_->elevation.load();
    f.azimuth = camera.azimuth;
    f.zoom = request_->zoom.load();
    f.image = toQImage(renderer_->render(scene, camera));
    // Mesa's rasteriser runs AVX code: without this the simulation's SSE code after a frame
    // pays the transition penalty of vector_state.h until the next vzeroupper.
    clearUpperVectorState();
  } catch (const std::exception& e) {
    clearUpperVectorState();
    const bool no_context = !renderer_;
    if (no_context) renderer_broken_ = true;  // no OSMesa: do not try at every safe point
    next_due_ = wallClock() + 0.5;
    if (failed_episode_ != f.episode || no_context) {
      failed_episode_ = f.episode;
      Q_EMIT renderFailed(QString::fromUtf8(e.what()));
    }
    return false;
  }
  const double t1 = wallClock();
  f.render_seconds = t1 - t0;
  frames_.fetch_add(1, std::memory_order_relaxed);
  render_seconds_.store(render_seconds_.load(std::memory_order_relaxed) + f.render_seconds,
                        std::memory_order_relaxed);
  // The next live frame: no sooner than 1/max_fps after this one began, and late enough that
  // rendering takes at most max_share of the wall time.
  next_due_ = std::max(t0 + min_interval_, t1 + f.render_seconds * share_factor_);
  if (!settled) request_->pending_since.store(t1);
  Q_EMIT frameReady(f);
  return true;
}

}  // namespace skygraph::app
