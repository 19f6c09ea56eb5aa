#pragma once

#include <memory>
#include <vector>

#include "sims/render/image.h"
#include "sims/render/scene.h"

struct osmesa_context;

namespace skygraph::render {

struct GlApi;
struct OsmesaLibrary;

// Draws scenes offscreen with OSMesa's software rasteriser, so it works without a display and
// inside the Qt app alike. Not thread-safe: one Renderer per thread.
class Renderer {
 public:
  // supersample > 1 renders at that multiple of the size and averages down, smoothing edges at
  // supersample^2 the fill cost. Throws std::invalid_argument for an empty size and
  // std::runtime_error when OSMesa cannot be loaded (the first Renderer loads it) or cannot
  // create a context.
  Renderer(int width, int height, int supersample = 1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Throws std::invalid_argument for a scene without shapes or with non-finite or negative
  // values, which would otherwise draw nothing or garbage silently.
  Image render(const Scene& scene, const Camera& camera);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  // Triangles of a unit sphere, or of a capsule split at the equator, as vertex arrays: per
  // vertex a unit normal and the sign (+1, -1, or 0 for spheres) of the half-length offset
  // along z. Arrays, not glBegin/glEnd, because call overhead dominated the frame time.
  struct RoundMesh {
    std::vector<float> normals;
    std::vector<float> offset_signs;
    std::vector<unsigned int> indices;
  };
  static RoundMesh makeRoundMesh(bool split);

  void makeGroundTexture();
  void drawSky(double horizon_ndc_y);
  void drawGround(const Scene& scene, double radius);
  void drawShape(const Shape& shape);
  void drawRound(const RoundMesh& mesh, double radius, double half_length);
  void drawBox(const std::array<double, 3>& size);

  int width_;
  int height_;
  int supersample_;
  const OsmesaLibrary* osmesa_ = nullptr;
  osmesa_context* context_ = nullptr;
  std::unique_ptr<GlApi> gl_;
  std::vector<uint8_t> buffer_;
  unsigned int ground_texture_ = 0;
  RoundMesh sphere_, capsule_;
  std::vector<float> box_normals_;
  std::vector<unsigned int> box_indices_;
  // Per-shape vertex positions, kept to avoid an allocation per shape.
  std::vector<float> positions_;
};

}  // namespace skygraph::render
