// The King Spider as the renderer draws it: its body and legs where the camera looks, the wall
// ahead of it when the camera looks that way.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>

#include "sims/bioloid/bioloid_node.h"
#include "sims/render/png.h"
#include "sims/render/renderer.h"
#include "tests/support/cli.h"

namespace skygraph {
namespace {

const uint8_t* pixel(const render::Image& image, int x, int y) {
  return &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
}

// Pixels in the window [x0, x1) x [y0, y1) that pass `is`.
template <typename F>
int count(const render::Image& img, int x0, int x1, int y0, int y1, F is) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += is(pixel(img, x, y));
  return n;
}

// The body is blue-gray (0.55, 0.6, 0.7): bluer than the neutral ground and sky haze. The leg
// servos are near-black (0.3, 0.3, 0.32), darker than any lit ground tile. The wall is warm
// (0.85, 0.75, 0.6): redder than anything else in the scene.
bool bodyColour(const uint8_t* p) {
  return p[2] - p[0] >= 18 && p[0] + p[1] + p[2] < 480;
}
bool servoColour(const uint8_t* p) {
  return std::abs(p[2] - p[0]) < 16 && p[0] + p[1] + p[2] < 200;
}
bool wallColour(const uint8_t* p) {
  return p[0] - p[2] >= 30;
}

render::Scene spiderScene(const bioloid::SpiderModel& model) {
  render::Scene scene;
  appendSpiderScene(model, scene);
  return scene;
}

TEST(SpiderRender, TheBodyAndLegsAreWhereTheCameraLooks) {
  bioloid::SpiderModel model;
  model.reset(BioloidNode::startPose());
  const render::Scene scene = spiderScene(model);
  ASSERT_EQ(scene.shapes.size(), 20u);  // 19 parts and the wall
  render::Renderer renderer(320, 240);
  render::Camera cam;
  cam.distance = scene.view_distance;
  const render::Image img = renderer.render(scene, cam);
  // The camera looks at the body: the middle of the picture is the body, the legs around it.
  // (Below the sky band, whose blue would pass for the body's.)
  const int centre_body = count(img, 120, 200, 75, 125, bodyColour);
  const int legs = count(img, 40, 280, 60, 200, servoColour);
  const int body_elsewhere =
      count(img, 0, 60, 60, 240, bodyColour) + count(img, 260, 320, 60, 240, bodyColour);
  std::printf("body pixels in the centre %d, servo pixels %d, body pixels at the sides %d\n",
              centre_body, legs, body_elsewhere);
  EXPECT_GT(centre_body, 800);  // of 4000 (1113 when written): the body's top fills the middle
  EXPECT_GT(legs, 800);
  EXPECT_EQ(body_elsewhere, 0);
  // The wall stands 1 m ahead, behind this camera: none of it shows.
  EXPECT_EQ(count(img, 0, 320, 0, 240, wallColour), 0);
  ASSERT_EQ(render::writePng(img, testing::TempDir() + "spider.png"), "");
}

TEST(SpiderRender, LookingForwardTheWallIsAhead) {
  bioloid::SpiderOptions o;
  o.wall_x = 0.4;
  bioloid::SpiderModel model(o);
  model.reset(BioloidNode::startPose());
  const render::Scene scene = spiderScene(model);
  render::Renderer renderer(320, 240);
  render::Camera cam;
  cam.distance = scene.view_distance;
  cam.azimuth = 180;  // behind the robot, looking along +x at the wall
  const render::Image img = renderer.render(scene, cam);
  const int wall = count(img, 0, 320, 0, 240, wallColour);
  const int body = count(img, 110, 210, 80, 160, bodyColour);
  std::printf("wall pixels %d, body pixels %d\n", wall, body);
  EXPECT_GT(wall, 5000);
  EXPECT_GT(body, 500);
  // The wall is beyond the robot: above it in the picture, not below.
  EXPECT_GT(count(img, 0, 320, 0, 110, wallColour), count(img, 0, 320, 130, 240, wallColour));
}

render::Image readPng(const std::filesystem::path& path) {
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

// `skygraph-run render` on a learning graph: a 3 FPS contact sheet as figure 4.18's, here of a
// 1 s episode, with the spider in every frame.
TEST(SpiderRender, SkygraphRunRendersTheCrawlingGraphAsAContactSheet) {
  const std::filesystem::path dir = test::freshDir("bioloid-render");
  const auto r =
      test::runCli({"render", (test::sourceDir() / "graphs/bioloid/crawl_dcob.json").string(),
                    "--set", "max_time=1", "--fps", "3", "--sheet-from", "0", "--sheet-frames", "4",
                    "--frames", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 0; k < 4; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d.png", k);
    const render::Image frame = readPng(dir / name);
    ASSERT_EQ(frame.width, 640) << name;
    EXPECT_GT(count(frame, 240, 400, 150, 330, bodyColour), 2000) << name;
  }
  const render::Image sheet = readPng(dir / "sheet.png");
  EXPECT_GT(sheet.width, 4 * 300);
}

}  // namespace
}  // namespace skygraph
