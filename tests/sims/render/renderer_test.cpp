#include "sims/render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "sims/render/png.h"

namespace skygraph::render {
namespace {

// Row-major rotation by `degrees` about the unit axis (x, y, z).
std::array<double, 9> rotation(double x, double y, double z, double degrees) {
  const double a = degrees * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a), t = 1 - c;
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
          t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
          t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

Scene threeShapes() {
  Scene scene;
  scene.shapes.push_back({Shape::Box, {0.4, 0.4, 0.4}, rotation(0, 0, 1, 20), {0, -0.6, 0.2},
                          {0.85f, 0.35f, 0.25f}});
  scene.shapes.push_back({Shape::Capsule, {0.12, 0.5, 0}, rotation(1, 0, 0, 30), {0, 0, 0.45},
                          {0.25f, 0.55f, 0.85f}});
  scene.shapes.push_back({Shape::Sphere, {0.2, 0, 0}, rotation(1, 0, 0, 0), {0, 0.6, 0.2},
                          {0.3f, 0.75f, 0.35f}});
  scene.follow = {0, 0, 0.3};
  return scene;
}

// A 1.1 m humanoid in a walking pose: torso, pelvis, head, two-segment arms and legs, feet.
Scene humanoid(double swing_degrees, double x = 0) {
  Scene scene;
  const std::array<float, 3> body = {0.82f, 0.84f, 0.88f}, limb = {0.95f, 0.55f, 0.15f},
                             dark = {0.25f, 0.27f, 0.32f};
  const auto upright = rotation(0, 0, 1, 0);
  auto add = [&](Shape::Kind kind, std::array<double, 3> size, std::array<double, 9> r,
                 std::array<double, 3> p, std::array<float, 3> color) {
    p[0] += x;
    scene.shapes.push_back({kind, size, r, p, color});
  };
  // A capsule hanging from `top`, pitched forward by `degrees` about y; returns its far joint.
  auto segment = [&](std::array<double, 3> top, double degrees, double length, double radius) {
    const double a = degrees * std::numbers::pi / 180;
    const std::array<double, 3> down = {-std::sin(a), 0, -std::cos(a)};
    add(Shape::Capsule, {radius, length, 0}, rotation(0, 1, 0, degrees),
        {top[0] + down[0] * length / 2, top[1], top[2] + down[2] * length / 2}, limb);
    return std::array<double, 3>{top[0] + down[0] * length, top[1], top[2] + down[2] * length};
  };
  add(Shape::Box, {0.18, 0.30, 0.34}, upright, {0, 0, 0.80}, body);
  add(Shape::Box, {0.14, 0.24, 0.10}, upright, {0, 0, 0.58}, dark);
  add(Shape::Sphere, {0.09, 0, 0}, upright, {0, 0, 1.08}, body);
  add(Shape::Capsule, {0.035, 0.04, 0}, upright, {0, 0, 0.99}, dark);
  for (const double side : {-1.0, 1.0}) {
    const double swing = side * swing_degrees;
    const auto knee = segment({0, side * 0.08, 0.55}, -swing, 0.24, 0.05);
    const auto ankle = segment(knee, -swing + std::max(0.0, swing), 0.25, 0.045);
    add(Shape::Box, {0.20, 0.09, 0.05}, upright, {ankle[0] + 0.04, ankle[1], 0.025}, dark);
    // Arms swing opposite to the legs, elbows bent forward.
    const auto elbow = segment({0, side * 0.21, 0.93}, 0.8 * swing, 0.2, 0.04);
    segment(elbow, 0.8 * swing + 30, 0.18, 0.035);
  }
  scene.follow = {x, 0, 0.55};
  return scene;
}

const uint8_t* pixel(const Image& image, int x, int y) {
  return &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
}

uint32_t packed(const uint8_t* p) { return p[0] << 16 | p[1] << 8 | p[2]; }

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

uint32_t bigEndian(const std::vector<uint8_t>& bytes, size_t at) {
  return uint32_t(bytes[at]) << 24 | uint32_t(bytes[at + 1]) << 16 |
         uint32_t(bytes[at + 2]) << 8 | uint32_t(bytes[at + 3]);
}

TEST(Renderer, DrawsShapesGroundAndSky) {
  Renderer renderer(320, 240);
  const Image image = renderer.render(threeShapes(), Camera{});
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgba.size(), 320u * 240 * 4);

  std::set<uint32_t> colors;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) colors.insert(packed(pixel(image, x, y)));
  }
  EXPECT_GT(colors.size(), 500u) << "a lit, shaded scene has many distinct colours";

  // The capsule at the image centre is blue-ish; sky and ground are grey-blue and grey.
  const uint8_t* centre = pixel(image, 160, 120);
  EXPECT_GT(centre[2], centre[0] + 40) << "capsule colour at the centre";
  const uint8_t* sky = pixel(image, 5, 2);
  EXPECT_NE(packed(centre), packed(sky));
  EXPECT_GT(sky[2], sky[0]) << "the sky is blue at the top";

  // The ground (grey, nearly neutral) fills the lower corners, with the grid giving variety.
  std::set<uint32_t> ground;
  for (int y = 200; y < 240; ++y) {
    for (const int x : {2, 20, 300, 317}) {
      const uint8_t* p = pixel(image, x, y);
      EXPECT_LT(std::abs(p[0] - p[2]), 40) << "neutral ground at " << x << "," << y;
      EXPECT_LT(p[2], sky[2] + 10);
      ground.insert(packed(p));
    }
  }
  EXPECT_GT(ground.size(), 3u);
  EXPECT_NE(packed(pixel(image, 2, 230)), packed(sky));
}

TEST(Renderer, ShadowDarkensTheGroundBehindTheShapes) {
  Scene scene;
  scene.shapes.push_back({Shape::Box, {0.5, 0.5, 0.5}, rotation(0, 0, 1, 0), {0, 0, 1.0},
                          {0.8f, 0.8f, 0.8f}});
  scene.ground_grid = false;
  Camera top;
  top.elevation = 89;
  top.distance = 4;
  Renderer renderer(200, 200);
  const Image image = renderer.render(scene, top);
  // Looking straight down, the shadow is offset from the box towards -(key light); count
  // ground pixels much darker than the plain ground at the corner.
  const int ground = pixel(image, 2, 2)[1];
  int dark = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4) dark += image.rgba[i + 1] < ground - 50;
  EXPECT_GT(dark, 500);
}

TEST(Renderer, RefusesEmptyImagesAndScenes) {
  try {
    Renderer renderer(0, 480);
    FAIL() << "a zero-size renderer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render: image size 0x480 is empty");
  }
  EXPECT_THROW(Renderer(640, -1), std::invalid_argument);
  Renderer renderer(64, 48);
  try {
    renderer.render(Scene{}, Camera{});
    FAIL() << "an empty scene was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render: the scene has no shapes");
  }
  Scene bad = threeShapes();
  bad.shapes[1].position[0] = NAN;
  EXPECT_THROW(renderer.render(bad, Camera{}), std::invalid_argument);
  Camera flat;
  flat.fov_y = 0;
  EXPECT_THROW(renderer.render(threeShapes(), flat), std::invalid_argument);
}

TEST(Renderer, TwoRenderersInterleave) {
  Renderer a(64, 48), b(32, 24);
  const Image first = a.render(threeShapes(), Camera{});
  b.render(humanoid(20), Camera{});
  EXPECT_EQ(a.render(threeShapes(), Camera{}).rgba, first.rgba);
}

TEST(Png, WritesAReadablePng) {
  Renderer renderer(160, 120);
  const Image image = renderer.render(threeShapes(), Camera{});
  const std::string path = testing::TempDir() + "skygraph_render_test.png";
  ASSERT_EQ(writePng(image, path), "");
  const auto bytes = readFile(path);
  ASSERT_GT(bytes.size(), 33u);
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, bytes.begin()));
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  EXPECT_EQ(bigEndian(bytes, 16), 160u);
  EXPECT_EQ(bigEndian(bytes, 20), 120u);
  std::remove(path.c_str());
}

TEST(Png, ReportsErrors) {
  Image broken{4, 4, std::vector<uint8_t>(10)};
  EXPECT_NE(writePng(broken, testing::TempDir() + "never.png"), "");
  Image fine{2, 2, std::vector<uint8_t>(16, 128)};
  EXPECT_NE(writePng(fine, "/nonexistent-dir/x.png"), "");
}

TEST(ContactSheet, LaysOutFramesWithCaptions) {
  Renderer renderer(160, 120);
  std::vector<Image> frames;
  std::vector<std::string> labels;
  for (int i = 0; i < 4; ++i) {
    Scene scene = threeShapes();
    scene.shapes[0].position[2] += 0.1 * i;
    frames.push_back(renderer.render(scene, Camera{}));
    labels.push_back("t = " + std::to_string(i) + ".25 s");
  }
  const Image row = contactSheet(frames, labels, 4);
  const Image grid = contactSheet(frames, labels, 2);
  EXPECT_EQ(row.height, grid.height / 2 + 1);
  EXPECT_EQ(row.width, 4 * 160 + 5 * 2);
  EXPECT_EQ(grid.width, 2 * 160 + 3 * 2);
  const int caption = row.height - 120 - 2 * 2;
  EXPECT_GT(caption, 7);
  EXPECT_EQ(row.rgba.size(), static_cast<size_t>(row.width) * row.height * 4);
  // The frame is copied verbatim; each caption strip holds dark text on white.
  EXPECT_EQ(packed(pixel(row, 2 + 10, 2 + 10)), packed(pixel(frames[0], 10, 10)));
  for (int i = 0; i < 4; ++i) {
    int dark = 0;
    const int x0 = 2 + i * 162;
    for (int y = 2 + 120; y < 2 + 120 + caption; ++y) {
      for (int x = x0; x < x0 + 160; ++x) dark += pixel(row, x, y)[0] < 100;
    }
    EXPECT_GT(dark, 40) << "caption " << i;
  }
  EXPECT_THROW(contactSheet({}, {}, 2), std::invalid_argument);
  EXPECT_THROW(contactSheet(frames, {"one"}, 2), std::invalid_argument);
  EXPECT_THROW(contactSheet(frames, labels, 0), std::invalid_argument);
}

TEST(ContactSheet, HumanoidPicturesForInspection) {
  Renderer renderer(640, 480, 2);
  const std::string dir = testing::TempDir();
  ASSERT_EQ(writePng(renderer.render(humanoid(25), Camera{}), dir + "render.png"), "");
  Renderer small(320, 240, 2);
  std::vector<Image> frames;
  std::vector<std::string> labels;
  for (int i = 0; i < 4; ++i) {
    frames.push_back(small.render(humanoid(25 * std::sin(i * 1.3), 0.3 * i), Camera{}));
    char label[32];
    std::snprintf(label, sizeof label, "t = %.2f s", 0.25 * i);
    labels.push_back(label);
  }
  ASSERT_EQ(writePng(contactSheet(frames, labels, 4), dir + "sheet.png"), "");
  std::printf("wrote %srender.png and %ssheet.png\n", dir.c_str(), dir.c_str());
}

}  // namespace
}  // namespace skygraph::render
