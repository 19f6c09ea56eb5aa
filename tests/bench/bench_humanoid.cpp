// Speed of the ODE humanoid: the bare model, a graph run through the engine, and rendering, for
// ODE's exact stepper (SkyAI's, the default) and for quickstep.
//   bench_humanoid [--graph PATH] [--episodes N] [--seconds S] [--set NAME=VALUE]... [--json FILE]
// bare: HumanoidModel stepped directly in 5 ms control steps with sinusoidal joint targets (the
//   robot stays upright) for S simulated seconds (default 20): simulated seconds per wall second
//   and microseconds per 0.2 ms physics step.
// engine: the graph run by the real runner (logging into a temporary run directory) for N
//   episodes (default 3) with each stepper (its Humanoid nodes' "stepper" set in a copy of the
//   graph); simulated seconds are the sum of episodes.csv's sim_time. engine / bare is the
//   engine's cost over bare stepping, measured in processor time.
// render_ms: mean time of one 640x480 frame of the robot (skygraph-run render's size and camera);
// render_ss2_ms: the same with 2x2 supersampling (the app's robot view).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/run/runner.h"
#include "nodes/register_all.h"
#include "sims/humanoid/humanoid_model.h"
#include "sims/humanoid/humanoid_node.h"
#include "sims/render/renderer.h"

namespace {

using namespace skygraph;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Processor time of the process, printed next to wall time: on a shared machine it is the
// steadier figure.
double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Arms swinging, knees bending and the hips rolling a little, slowly enough to stay upright.
Eigen::VectorXd sineTargets(double t) {
  constexpr double w = 2 * std::numbers::pi;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(humanoid::kJointCount);
  q[1] = 0.8 * std::sin(w * 1.0 * t);
  q[4] = 0.8 * std::sin(w * 1.0 * t + 1.0);
  q[3] = 0.6 * std::sin(w * 1.5 * t);
  q[6] = -0.6 * std::sin(w * 1.5 * t);
  q[2] = -0.2 - 0.2 * std::sin(w * 0.7 * t);
  q[5] = 0.2 + 0.2 * std::sin(w * 0.7 * t);
  const double bend = 1 - std::cos(w * 0.5 * t);
  q[8] = q[13] = 0.15 * bend;
  q[9] = q[14] = -0.3 * bend;
  q[10] = q[15] = 0.15 * bend;
  const double roll = 0.05 * std::sin(w * 0.5 * t);
  q[7] = q[12] = roll;
  q[11] = q[16] = -roll;
  return q;
}

struct BareResult {
  double sim_per_wall = 0;
  double sim_per_cpu = 0;
  double us_per_physics_step = 0;
  bool upright = false;
};

// iterations 0: the exact stepper; otherwise quickstep with that many iterations.
BareResult benchBare(double seconds, int iterations) {
  humanoid::HumanoidOptions o;
  o.quick_step = iterations > 0;
  if (iterations > 0) o.quick_step_iterations = iterations;
  humanoid::HumanoidModel model(o);
  constexpr double kControl = 0.005;
  const long steps = std::max(1L, std::lround(seconds / kControl));
  const auto t0 = Clock::now();
  const double c0 = cpuSeconds();
  for (long k = 0; k < steps; ++k) {
    model.setTargets(sineTargets(static_cast<double>(k) * kControl));
    model.step(kControl);
  }
  const double wall = secondsSince(t0);
  const double cpu = cpuSeconds() - c0;
  BareResult r;
  r.sim_per_wall = model.time() / wall;
  r.sim_per_cpu = model.time() / cpu;
  r.us_per_physics_step = 1e6 * wall / (model.time() / o.time_step);
  r.upright = !model.unstable() && model.bodyHeight() > 0.2;
  return r;
}

render::Scene robotScene(const humanoid::HumanoidModel& model) {
  render::Scene scene;
  appendHumanoidScene(model, scene);
  return scene;
}

double benchRender(int frames, int supersample) {
  humanoid::HumanoidModel model;
  std::vector<render::Scene> scenes;
  for (int i = 0; i < 10; ++i) {
    model.setTargets(sineTargets(0.1 * i));
    model.step(0.1);
    scenes.push_back(robotScene(model));
  }
  render::Renderer renderer(640, 480, supersample);
  render::Camera camera;
  camera.distance = scenes[0].view_distance;
  renderer.render(scenes[0], camera);  // warm-up: textures, first-use costs
  const auto t0 = Clock::now();
  for (int i = 0; i < frames; ++i) renderer.render(scenes[static_cast<size_t>(i) % scenes.size()], camera);
  return 1e3 * secondsSince(t0) / frames;
}

struct EngineResult {
  bool ok = false;
  double sim_seconds = 0;
  double wall = 0;
  double cpu = 0;
  double steps = 0;
  double stepping = 0;  // wall seconds inside HumanoidModel::step
};

// A copy of `graph` in `dir` whose Humanoid nodes step with `stepper`; empty if it cannot be read.
std::filesystem::path withStepper(const std::filesystem::path& graph, const std::string& stepper,
                                  const std::filesystem::path& dir) {
  std::ifstream in(graph);
  Json g = Json::parse(in, nullptr, false);
  if (g.is_discarded() || !g.contains("nodes") || !g["nodes"].is_array()) return {};
  for (Json& n : g["nodes"])
    if (n.value("type", "") == "Humanoid") n["params"]["stepper"] = stepper;
  std::filesystem::create_directories(dir);
  const auto copy = dir / ("graph_" + stepper + ".json");
  std::ofstream(copy) << g.dump(2) << "\n";
  return copy;
}

EngineResult benchEngine(const std::filesystem::path& graph, const std::string& stepper,
                         long episodes,
                         const std::vector<std::pair<std::string, std::string>>& sets) {
  namespace fs = std::filesystem;
  NodeRegistry registry;
  registerAllNodes(registry);
  const fs::path tmp = fs::temp_directory_path() / "skygraph-bench-humanoid";
  fs::remove_all(tmp);
  EngineResult r;
  const fs::path copy = withStepper(graph, stepper, tmp / "graph");
  if (copy.empty()) {
    std::fprintf(stderr, "%s: not a graph file\n", graph.string().c_str());
    return r;
  }
  RunOptions o;
  o.graph_file = copy;
  o.episodes = episodes;
  o.seed = 1;
  o.out_dir = tmp / "run";
  o.sets = sets;
  std::ostringstream sink, err;
  const auto t0 = Clock::now();
  const double c0 = cpuSeconds();
  const double s0 = humanoid::HumanoidModel::steppingSeconds();
  const int code = startRun(o, registry, sink, err);
  r.wall = secondsSince(t0);
  r.stepping = humanoid::HumanoidModel::steppingSeconds() - s0;
  r.cpu = cpuSeconds() - c0;
  if (code != kExitOk) {
    std::fprintf(stderr, "%s: run failed (exit %d):\n%s", graph.string().c_str(), code,
                 err.str().c_str());
    return r;
  }
  // episode,return,steps,actions,sim_time,wall_time
  std::ifstream csv(tmp / "run" / "episodes.csv");
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string f[6];
    for (auto& x : f) std::getline(row, x, ',');
    r.steps += std::stod(f[2]);
    r.sim_seconds += std::stod(f[4]);
  }
  fs::remove_all(tmp);
  r.ok = r.sim_seconds > 0;
  if (!r.ok) std::fprintf(stderr, "%s: the run logged no simulated time\n", graph.string().c_str());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string graph = SKYGRAPH_SOURCE_DIR "/graphs/humanoid/crawl/3dof_grid_dcob.json";
  long episodes = 3;
  double seconds = 20;
  std::string json_file;
  std::vector<std::pair<std::string, std::string>> sets;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--graph") && more) {
      graph = argv[++i];
    } else if (!std::strcmp(argv[i], "--episodes") && more) {
      episodes = std::max(1L, std::atol(argv[++i]));
    } else if (!std::strcmp(argv[i], "--seconds") && more) {
      seconds = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--json") && more) {
      json_file = argv[++i];
    } else if (!std::strcmp(argv[i], "--set") && more && std::strchr(argv[i + 1], '=')) {
      const std::string kv = argv[++i];
      sets.emplace_back(kv.substr(0, kv.find('=')), kv.substr(kv.find('=') + 1));
    } else {
      std::fprintf(stderr,
                   "usage: bench_humanoid [--graph PATH] [--episodes N] [--seconds S] "
                   "[--set NAME=VALUE]... [--json FILE]\n");
      return 2;
    }
  }
  if (!std::filesystem::exists(graph)) {
    std::fprintf(stderr, "bench_humanoid: %s does not exist; pass --graph PATH (e.g. %s)\n",
                 graph.c_str(), SKYGRAPH_SOURCE_DIR "/graphs/humanoid/stand.json");
    return 2;
  }
  if (!(seconds > 0)) {
    std::fprintf(stderr, "bench_humanoid: --seconds must be > 0\n");
    return 2;
  }

  std::printf("bare HumanoidModel, %.0f simulated s of sinusoidal targets, 5 ms control steps\n",
              seconds);
  std::printf("  %-14s %12s %16s %11s %8s\n", "stepper", "sim s/wall s", "us/physics step",
              "sim s/cpu s", "upright");
  BareResult bare_exact, bare_quick;
  for (int it : {0, 20, 10}) {
    const BareResult b = benchBare(seconds, it);
    if (it == 0) bare_exact = b;
    if (it == 20) bare_quick = b;
    const std::string name = it == 0 ? "exact" : "quick, " + std::to_string(it) + " it";
    std::printf("  %-14s %12.2f %16.2f %11.2f %8s%s\n", name.c_str(), b.sim_per_wall,
                b.us_per_physics_step, b.sim_per_cpu, b.upright ? "yes" : "NO",
                it == 0 ? "   (default)" : it == 20 ? "   (\"quick\")" : "");
  }

  const double render_ms = benchRender(30, 1);
  std::printf("render 640x480 (supersample 1): %.2f ms per frame\n", render_ms);
  const double render_ss2_ms = benchRender(30, 2);
  std::printf("render 640x480 (supersample 2): %.2f ms per frame\n", render_ss2_ms);

  std::printf("engine: %s, %ld episodes\n", graph.c_str(), episodes);
  Json engine = Json::object();
  for (const auto& [stepper, bare] : {std::pair{"exact", bare_exact}, {"quick", bare_quick}}) {
    const EngineResult e = benchEngine(graph, stepper, episodes, sets);
    if (!e.ok) return 3;
    const double sim_per_wall = e.sim_seconds / e.wall;
    // What the run spent outside the model's stepping (graph, learner, logging), over the
    // stepping itself: the same motions, so the figure does not depend on what was learned.
    const double overhead = (e.wall - e.stepping) / e.stepping;
    std::printf("  %-6s %.2f simulated s in %.2f wall s: %.2f sim s/wall s (%.1f us per control "
                "step); %.2f sim s/cpu s; engine over bare stepping: %.1f%% (%.2f s of %.2f)\n",
                stepper, e.sim_seconds, e.wall, sim_per_wall, 1e6 * e.wall / e.steps,
                e.sim_seconds / e.cpu, 100 * overhead, e.wall - e.stepping, e.wall);
    engine[stepper] = {{"sim_per_wall", sim_per_wall},
                       {"bare_sim_per_wall", bare.sim_per_wall},
                       {"us_per_physics_step", bare.us_per_physics_step},
                       {"engine_overhead", overhead}};
  }

  if (!json_file.empty()) {
    const Json out = {{"engine", engine}, {"render_ms", render_ms}, {"render_ss2_ms", render_ss2_ms}};
    std::ofstream file(json_file);
    file << out.dump(2) << "\n";
    if (!file) {
      std::fprintf(stderr, "bench_humanoid: cannot write %s\n", json_file.c_str());
      return 3;
    }
  }
  return 0;
}
