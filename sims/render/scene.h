#pragma once

#include <array>
#include <vector>

namespace skygraph::render {

// A solid to draw; engines convert their bodies into these so the renderer needs no engine.
struct Shape {
  enum Kind { Box, Capsule, Sphere };
  Kind kind = Box;
  // Box: full lengths along local x, y, z. Capsule: radius, length of the cylinder part along
  // local z. Sphere: radius. Unused entries are ignored.
  std::array<double, 3> size{0.1, 0.1, 0.1};
  // Row-major 3x3 rotation taking local coordinates to world coordinates.
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> position{};
  std::array<float, 3> color{0.7f, 0.7f, 0.7f};
};

// World frame: z is up and the ground is the plane z = 0.
struct Scene {
  std::vector<Shape> shapes;
  bool ground_grid = true;
  // Side of one checker tile of the ground, in metres.
  double grid_spacing = 0.5;
  // The point the camera follows, usually the robot's base.
  std::array<double, 3> follow{};
  // How far a camera stands from `follow` to frame what the scene shows (a source that draws a
  // small robot sets it closer), so every viewer frames a scene alike.
  double view_distance = 3.0;
};

// An orbit camera around Scene::follow + look_at_offset.
struct Camera {
  double distance = 3.0;
  // Degrees about world z from +x to the camera's position.
  double azimuth = -60.0;
  // Degrees above the ground plane; clamped to (-89, 89) so "up" stays defined.
  double elevation = 20.0;
  // Vertical field of view in degrees.
  double fov_y = 45.0;
  std::array<double, 3> look_at_offset{};
};

}  // namespace skygraph::render
