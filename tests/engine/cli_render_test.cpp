// skygraph-run loads OSMesa (and LLVM with it) only when it draws: a command that draws nothing
// starts in a few ms (tests/bench/bench_startup), and `render` still draws the robot.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <memory>

#include "engine/file/graph_file.h"
#include "sims/render/image.h"
#include "sims/render/renderer.h"
#include "sims/render/scene_source.h"
#include "tests/support/cli.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::runCli;

const std::string kStand = (test::sourceDir() / "graphs/humanoid/stand.json").string();
const std::string kDcob = (test::sourceDir() / "graphs/maze2d/dcob.json").string();

// The loader's trace is long: its end holds the failure.
std::string tail(const std::string& s) {
  return s.size() > 2000 ? s.substr(s.size() - 2000) : s;
}

bool loadsOsmesa(const test::CliResult& r) {
  return r.err.find("libOSMesa") != std::string::npos || r.err.find("libLLVM") != std::string::npos;
}

render::Image readPng(const fs::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  render::Image image;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return image;
  png.format = PNG_FORMAT_RGBA;
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) return {};
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  return image;
}

// Share of pixels whose channels differ by more than `tolerance` somewhere.
double differingShare(const render::Image& a, const render::Image& b, int tolerance) {
  size_t differing = 0;
  for (size_t p = 0; p + 3 < a.rgba.size(); p += 4)
    for (size_t c = 0; c < 3; ++c)
      if (std::abs(a.rgba[p + c] - b.rgba[p + c]) > tolerance) {
        ++differing;
        break;
      }
  return static_cast<double>(differing) / (a.rgba.size() / 4);
}

// The ground and sky of `scene` without its bodies: the renderer needs one shape, so a speck
// buried below the ground stands in for them.
render::Scene withoutBodies(render::Scene scene) {
  render::Shape speck;
  speck.kind = render::Shape::Sphere;
  speck.size = {1e-4, 0, 0};
  speck.position = {scene.follow[0], scene.follow[1], -1.0};
  scene.shapes = {speck};
  return scene;
}

TEST(CliRender, CommandsThatDrawNothingDoNotLoadOsmesa) {
  const fs::path dir = test::freshDir("cli-render-no-osmesa");
  const std::vector<std::vector<std::string>> commands = {
      {"--version"},
      {"nodes"},
      {"validate", kDcob},
      {"validate", kStand},
      {"run", kStand, "--episodes", "1", "--out", (dir / "run").string()}};
  for (const auto& args : commands) {
    const auto r = runCli(args, {{"LD_DEBUG", "libs"}});
    EXPECT_EQ(r.code, 0) << args[0] << ": " << tail(r.err);
    // The loader names every library it opens, dlopen too; a check that cannot see anything
    // would pass vacuously, hence libstdc++.
    EXPECT_NE(r.err.find("libstdc++"), std::string::npos) << args[0];
    EXPECT_FALSE(loadsOsmesa(r)) << args[0] << " loads OSMesa";
  }
}

TEST(CliRender, RenderLoadsOsmesaAndDrawsTheRobot) {
  const fs::path dir = test::freshDir("cli-render-robot");
  const auto r =
      runCli({"render", kStand, "--fps", "1", "--frames", dir.string()}, {{"LD_DEBUG", "libs"}});
  ASSERT_EQ(r.code, 0) << tail(r.err);
  EXPECT_TRUE(loadsOsmesa(r));
  const render::Image frame = readPng(dir / "frame-00000.png");
  ASSERT_EQ(frame.width, 640);
  ASSERT_EQ(frame.height, 480);
  EXPECT_TRUE(fs::exists(dir / "sheet.png"));

  // The same first frame drawn here, from the graph's reset state, with and without the robot.
  LoadOptions lo;
  lo.seed = 1;
  LoadResult g = loadGraphFile(kStand, test::registry(), lo);
  ASSERT_TRUE(g.ok()) << formatProblems(g.problems);
  g.graph->resetAll();
  render::Scene scene;
  for (const auto& m : g.graph->modules())
    if (auto* s = dynamic_cast<const render::SceneSource*>(m.get())) s->appendScene(scene);
  ASSERT_FALSE(scene.shapes.empty());
  render::Camera camera;
  camera.distance = scene.view_distance;
  render::Renderer renderer(640, 480);
  const render::Image robot = renderer.render(scene, camera);
  const render::Image empty = renderer.render(withoutBodies(scene), camera);
  EXPECT_LT(differingShare(frame, robot, 2), 0.001) << "the CLI drew another scene";
  // The standing robot and its shadow cover about 5% of the frame.
  EXPECT_GT(differingShare(frame, empty, 24), 0.03) << "no robot in the frame";
}

TEST(CliRender, RenderNamesTheOsmesaFileItCannotLoad) {
  const fs::path dir = test::freshDir("cli-render-missing-osmesa");
  const std::string missing = (dir / "no-such-libOSMesa.so.8").string();
  const auto r =
      runCli({"render", kStand, "--frames", dir.string()}, {{"SKYGRAPH_OSMESA", missing}});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("cannot load OSMesa from " + missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("libosmesa6"), std::string::npos) << r.err;
  // It fails before running the episodes, and draws nothing.
  EXPECT_EQ(r.out.find("rendered"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "frame-00000.png"));
}

}  // namespace
}  // namespace skygraph
