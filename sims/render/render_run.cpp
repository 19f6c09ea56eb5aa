#include "sims/render/render_run.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <ostream>
#include <sstream>

#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "sims/render/png.h"
#include "sims/render/renderer.h"
#include "sims/render/scene_source.h"

namespace skygraph::render {

namespace fs = std::filesystem;

namespace {

// Writes one drawn episode's frames and its contact sheet into `dir`; an error text or empty.
std::string writeEpisode(const std::vector<Image>& frames, const std::vector<double>& times,
                         int sheet_frames, double sheet_from, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create " + dir.string() + ": " + ec.message();
  for (size_t i = 0; i < frames.size(); ++i) {
    std::ostringstream name;
    name << "frame-" << std::setw(5) << std::setfill('0') << i << ".png";
    if (auto e = writePng(frames[i], (dir / name.str()).string()); !e.empty()) return e;
  }
  // The sheet: frames spread evenly over the episode, or consecutive ones from sheet_from on;
  // each with its time.
  std::vector<Image> picked;
  std::vector<std::string> labels;
  size_t first = 0;
  if (sheet_from >= 0)
    while (first + 1 < frames.size() && times[first] + 1e-9 < sheet_from) ++first;
  const size_t available = frames.size() - first;
  const size_t n = std::min(available, static_cast<size_t>(std::max(1, sheet_frames)));
  for (size_t k = 0; k < n; ++k) {
    const size_t spread = n == 1 ? 0 : k * (frames.size() - 1) / (n - 1);
    const size_t i = sheet_from >= 0 ? first + k : spread;
    picked.push_back(frames[i]);
    std::ostringstream label;
    label << "t = " << std::fixed << std::setprecision(2) << times[i] << " s";
    labels.push_back(label.str());
  }
  if (picked.empty()) return {};
  // One row of up to 8 frames, as the thesis's sheets; more wrap onto further rows.
  return writePng(contactSheet(picked, labels, static_cast<int>(std::min<size_t>(picked.size(), 8))),
                  (dir / "sheet.png").string());
}

}  // namespace

int renderRun(const RenderOptions& o, const NodeRegistry& registry, std::ostream& out,
              std::ostream& err) {
  if (o.width < 1 || o.height < 1) {
    err << "error: render: image size " << o.width << "x" << o.height << " is empty\n";
    return 2;
  }
  if (!(o.fps > 0) || o.episodes < 1) {
    err << "error: render: --fps must be > 0 and --episodes >= 1\n";
    return 2;
  }
  std::set<long> drawn(o.draw.begin(), o.draw.end());
  if (drawn.empty()) drawn.insert(o.episodes - 1);
  if (*drawn.begin() < 0 || *drawn.rbegin() >= o.episodes) {
    const long bad = *drawn.begin() < 0 ? *drawn.begin() : *drawn.rbegin();
    err << "error: render: --draw lists episode " << bad << ", but the run has episodes 0 to "
        << o.episodes - 1 << "\n";
    return 2;
  }
  LoadOptions lo;
  lo.sets = o.sets;
  lo.seed = o.seed;
  LoadResult r = loadGraphFile(o.graph_file, registry, lo);
  if (!r.ok()) {
    err << formatProblems(r.problems);
    return 2;
  }
  EpisodeLoop* loop = nullptr;
  std::vector<const SceneSource*> sources;
  for (const auto& m : r.graph->modules()) {
    if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
    if (auto* s = dynamic_cast<const SceneSource*>(m.get())) sources.push_back(s);
  }
  if (sources.empty()) {
    err << "error: " << o.graph_file.string()
        << ": nothing to render: no node of the graph draws a scene (a simulator such as "
           "Humanoid does)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(o.frames_dir, ec);
  if (ec) {
    err << "error: cannot create " << o.frames_dir.string() << ": " << ec.message() << "\n";
    return 2;
  }
  try {
    Renderer renderer(o.width, o.height);
    r.graph->resetAll();
    for (long e = 0; e <= *drawn.rbegin(); ++e) {
      if (!drawn.count(e)) {
        loop->runEpisode(e);
        continue;
      }
      // Drawn every 1/fps of simulated time, from the episode's reset state on (the loop's
      // first safe point).
      std::vector<Image> frames;
      std::vector<double> times;
      double next = 0;
      auto draw = [&] {
        const double t = static_cast<const OutPort<double>*>(loop->port("time"))->get();
        if (t + 1e-9 < next) return;
        next += 1.0 / o.fps;
        Scene scene;
        for (const SceneSource* s : sources) s->appendScene(scene);
        if (scene.shapes.empty()) return;
        Camera cam;
        cam.distance = scene.view_distance;
        frames.push_back(renderer.render(scene, cam));
        times.push_back(t);
      };
      loop->setSafePointHook(draw);
      const EpisodeResult result = loop->runEpisode(e);
      loop->setSafePointHook(nullptr);
      const fs::path dir =
          drawn.size() == 1 ? o.frames_dir : o.frames_dir / ("episode-" + std::to_string(e));
      const std::string problem = writeEpisode(frames, times, o.sheet_frames, o.sheet_from, dir);
      if (!problem.empty()) {
        err << "error: " << problem << "\n";
        return 3;
      }
      out << "rendered " << frames.size() << " frames of episode " << e << " (return "
          << result.total_return << ") into " << dir.string()
          << " (contact sheet: " << (dir / "sheet.png").string() << ")\n";
    }
  } catch (const RunFailure& f) {
    err << "error: module '" << f.moduleId() << "': " << f.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    err << "error: render: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

}  // namespace skygraph::render
