#include "sims/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sims/render/gl_api.h"
#include "sims/render/osmesa_library.h"

namespace skygraph::render {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Round shapes' tessellation. llvmpipe lights every vertex on the drawing thread, so vertices
// are most of a frame: 24 x 14 took 14-18 ms a 640x480 frame, 16 x 10 takes 7-9 ms, and at
// the robot's size in the picture the two look the same (bench_humanoid).
constexpr int kSlices = 16;
// Even, so capsules can split the sphere at its equator.
constexpr int kStacks = 10;
constexpr int kGroundTexels = 256;
constexpr float kZenith[3] = {0.40f, 0.58f, 0.84f};
constexpr float kHorizon[3] = {0.85f, 0.89f, 0.94f};

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

template <size_t N>
bool allFinite(const std::array<double, N>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

void validate(const Scene& scene, const Camera& camera) {
  if (scene.shapes.empty()) throw std::invalid_argument("render: the scene has no shapes");
  for (size_t i = 0; i < scene.shapes.size(); ++i) {
    const Shape& s = scene.shapes[i];
    const std::string which = "render: shape " + std::to_string(i);
    if (!allFinite(s.position) || !allFinite(s.rotation)) {
      throw std::invalid_argument(which + " has a non-finite position or rotation");
    }
    if (!allFinite(s.size) || std::any_of(s.size.begin(), s.size.end(),
                                          [](double v) { return v < 0; })) {
      throw std::invalid_argument(which + " has a non-finite or negative size");
    }
  }
  if (!allFinite(scene.follow) || !allFinite(camera.look_at_offset)) {
    throw std::invalid_argument("render: the camera target is not finite");
  }
  if (!(camera.distance > 0) || !std::isfinite(camera.distance)) {
    throw std::invalid_argument("render: camera distance " + std::to_string(camera.distance) +
                                " must be positive");
  }
  if (!(camera.fov_y > 0 && camera.fov_y < 180)) {
    throw std::invalid_argument("render: camera fov_y " + std::to_string(camera.fov_y) +
                                " must be in (0, 180) degrees");
  }
  if (!std::isfinite(camera.azimuth) || !std::isfinite(camera.elevation)) {
    throw std::invalid_argument("render: camera angles are not finite");
  }
  if (!(scene.grid_spacing > 0) || !std::isfinite(scene.grid_spacing)) {
    throw std::invalid_argument("render: grid_spacing must be positive");
  }
}

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// Unit vector towards a point at the given azimuth and elevation, z up.
Vec3 direction(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kDegree, el = elevation_deg * kDegree;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// The column-major view matrix of gluLookAt with z up.
std::array<double, 16> lookAt(const Vec3& eye, const Vec3& target) {
  const Vec3 f = normalized(sub(target, eye));
  const Vec3 s = normalized(cross(f, {0, 0, 1}));
  const Vec3 u = cross(s, f);
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  return {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
          -dot(s, eye), -dot(u, eye), dot(f, eye), 1};
}

std::array<double, 16> modelMatrix(const Shape& s) {
  const auto& r = s.rotation;
  return {r[0], r[3], r[6], 0, r[1], r[4], r[7], 0, r[2], r[5], r[8], 0,
          s.position[0], s.position[1], s.position[2], 1};
}

// Flattens geometry onto z = 0 along the direction towards a light at infinity.
std::array<double, 16> shadowMatrix(const Vec3& to_light) {
  return {1, 0, 0, 0, 0, 1, 0, 0, -to_light[0] / to_light[2], -to_light[1] / to_light[2], 0, 0,
          0, 0, 0, 1};
}

}  // namespace

Renderer::Renderer(int width, int height, int supersample)
    : width_(width), height_(height), supersample_(supersample) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("render: image size " + sizeText(width, height) + " is empty");
  }
  if (supersample < 1 || supersample > 4) {
    throw std::invalid_argument("render: supersample " + std::to_string(supersample) +
                                " must be 1 to 4");
  }
  osmesa_ = &OsmesaLibrary::get();
  // Stencil bits keep overlapping shadow polygons from darkening the ground twice.
  context_ = osmesa_->CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_ == nullptr) throw std::runtime_error("render: OSMesa could not create a context");
  try {
    const int w = width * supersample, h = height * supersample;
    buffer_.resize(static_cast<size_t>(w) * h * 4);
    if (!osmesa_->MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw std::runtime_error("render: OSMesa could not bind a " + sizeText(w, h) + " buffer");
    }
    gl_ = std::make_unique<GlApi>(GlApi::load(*osmesa_));
    makeGroundTexture();
  } catch (...) {
    osmesa_->DestroyContext(context_);
    throw;
  }
  sphere_ = makeRoundMesh(false);
  capsule_ = makeRoundMesh(true);
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {-1.0f, 1.0f}) {
      const auto base = static_cast<unsigned int>(box_normals_.size() / 3);
      for (int k = 0; k < 4; ++k) {
        for (int c = 0; c < 3; ++c) box_normals_.push_back(c == axis ? sign : 0.0f);
      }
      for (const unsigned int i : {0u, 1u, 2u, 0u, 2u, 3u}) box_indices_.push_back(base + i);
    }
  }
}

Renderer::~Renderer() { osmesa_->DestroyContext(context_); }

void Renderer::makeGroundTexture() {
  const GlApi& gl = *gl_;
  // One texture period holds 2x2 tiles, so the checker repeats with GL_REPEAT.
  const int half = kGroundTexels / 2;
  std::vector<uint8_t> level(kGroundTexels * kGroundTexels * 4);
  for (int y = 0; y < kGroundTexels; ++y) {
    for (int x = 0; x < kGroundTexels; ++x) {
      const bool dark = (x < half) != (y < half);
      const bool line = x % half == 0 || x % half == half - 1 || y % half == 0 ||
                        y % half == half - 1;
      const float shade = line ? 0.60f : dark ? 0.74f : 0.82f;
      uint8_t* p = &level[(y * kGroundTexels + x) * 4];
      p[0] = static_cast<uint8_t>(255 * shade * 0.97f);
      p[1] = static_cast<uint8_t>(255 * shade * 0.98f);
      p[2] = static_cast<uint8_t>(255 * shade);
      p[3] = 255;
    }
  }
  gl.GenTextures(1, &ground_texture_);
  gl.BindTexture(GL_TEXTURE_2D, ground_texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Mipmaps built here by box filtering, so the distant grid blurs into grey instead of
  // shimmering moire.
  int size = kGroundTexels;
  for (int lod = 0;; ++lod) {
    gl.TexImage2D(GL_TEXTURE_2D, lod, GL_RGBA, size, size, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                  level.data());
    if (size == 1) break;
    const int next = size / 2;
    std::vector<uint8_t> smaller(next * next * 4);
    for (int y = 0; y < next; ++y) {
      for (int x = 0; x < next; ++x) {
        for (int c = 0; c < 4; ++c) {
          const int sum = level[((2 * y) * size + 2 * x) * 4 + c] +
                          level[((2 * y) * size + 2 * x + 1) * 4 + c] +
                          level[((2 * y + 1) * size + 2 * x) * 4 + c] +
                          level[((2 * y + 1) * size + 2 * x + 1) * 4 + c];
          smaller[(y * next + x) * 4 + c] = static_cast<uint8_t>((sum + 2) / 4);
        }
      }
    }
    level = std::move(smaller);
    size = next;
  }
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
}

void Renderer::drawSky(double horizon_ndc_y) {
  const GlApi& gl = *gl_;
  const double h = std::clamp(horizon_ndc_y, -1.0, 1.0);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.Begin(GL_QUADS);
  gl.Color3f(kZenith[0], kZenith[1], kZenith[2]);
  gl.Vertex2d(1, 1);
  gl.Vertex2d(-1, 1);
  gl.Color3f(kHorizon[0], kHorizon[1], kHorizon[2]);
  gl.Vertex2d(-1, h);
  gl.Vertex2d(1, h);
  gl.End();
}

void Renderer::drawGround(const Scene& scene, double radius) {
  const GlApi& gl = *gl_;
  if (scene.ground_grid) {
    gl.Enable(GL_TEXTURE_2D);
    gl.BindTexture(GL_TEXTURE_2D, ground_texture_);
    gl.Color3f(1, 1, 1);
  } else {
    gl.Color3f(0.78f, 0.79f, 0.80f);
  }
  const double period = 2 * scene.grid_spacing;
  // Split into cells so per-vertex fog stays close to per-pixel fog.
  constexpr int kCells = 12;
  const double x0 = scene.follow[0] - radius, y0 = scene.follow[1] - radius;
  const double step = 2 * radius / kCells;
  gl.Normal3d(0, 0, 1);
  gl.Begin(GL_QUADS);
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      const double xs[4] = {x0 + i * step, x0 + (i + 1) * step, x0 + (i + 1) * step,
                            x0 + i * step};
      const double ys[4] = {y0 + j * step, y0 + j * step, y0 + (j + 1) * step,
                            y0 + (j + 1) * step};
      for (int k = 0; k < 4; ++k) {
        gl.TexCoord2d(xs[k] / period, ys[k] / period);
        gl.Vertex3d(xs[k], ys[k], 0);
      }
    }
  }
  gl.End();
  gl.Disable(GL_TEXTURE_2D);
}

Renderer::RoundMesh Renderer::makeRoundMesh(bool split) {
  // Rings run from the top pole to the bottom one; a capsule repeats the equator ring shifted
  // down, and the band between the two copies is its cylinder.
  struct Ring {
    double polar;
    float sign;
  };
  std::vector<Ring> rings;
  const float top = split ? 1.0f : 0.0f;
  for (int i = 0; i <= kStacks / 2; ++i) rings.push_back({std::numbers::pi * i / kStacks, top});
  for (int i = split ? kStacks / 2 : kStacks / 2 + 1; i <= kStacks; ++i) {
    rings.push_back({std::numbers::pi * i / kStacks, -top});
  }
  RoundMesh mesh;
  for (const Ring& ring : rings) {
    for (int j = 0; j <= kSlices; ++j) {
      const double phi = 2 * std::numbers::pi * j / kSlices;
      mesh.normals.push_back(static_cast<float>(std::sin(ring.polar) * std::cos(phi)));
      mesh.normals.push_back(static_cast<float>(std::sin(ring.polar) * std::sin(phi)));
      mesh.normals.push_back(static_cast<float>(std::cos(ring.polar)));
      mesh.offset_signs.push_back(ring.sign);
    }
  }
  const unsigned int stride = kSlices + 1;
  for (unsigned int r = 0; r + 1 < rings.size(); ++r) {
    for (unsigned int j = 0; j < kSlices; ++j) {
      const unsigned int a = r * stride + j, b = a + stride;
      for (const unsigned int i : {a, b, a + 1, a + 1, b, b + 1}) mesh.indices.push_back(i);
    }
  }
  return mesh;
}

void Renderer::drawRound(const RoundMesh& mesh, double radius, double half_length) {
  const GlApi& gl = *gl_;
  const size_t count = mesh.offset_signs.size();
  positions_.resize(3 * count);
  const auto r = static_cast<float>(radius), h = static_cast<float>(half_length);
  for (size_t i = 0; i < count; ++i) {
    positions_[3 * i] = r * mesh.normals[3 * i];
    positions_[3 * i + 1] = r * mesh.normals[3 * i + 1];
    positions_[3 * i + 2] = r * mesh.normals[3 * i + 2] + h * mesh.offset_signs[i];
  }
  gl.VertexPointer(3, GL_FLOAT, 0, positions_.data());
  gl.NormalPointer(GL_FLOAT, 0, mesh.normals.data());
  gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT,
                  mesh.indices.data());
}

void Renderer::drawBox(const std::array<double, 3>& size) {
  const GlApi& gl = *gl_;
  positions_.clear();
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (const double sign : {-1.0, 1.0}) {
      // Corners counter-clockwise seen from outside, matching the normals built with them.
      const double corner_u[4] = {-1, 1, 1, -1};
      const double corner_v[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        float p[3];
        p[axis] = static_cast<float>(sign * size[axis] / 2);
        p[u] = static_cast<float>(corner_u[k] * size[u] / 2);
        p[v] = static_cast<float>(sign * corner_v[k] * size[v] / 2);
        positions_.insert(positions_.end(), p, p + 3);
      }
    }
  }
  gl.VertexPointer(3, GL_FLOAT, 0, positions_.data());
  gl.NormalPointer(GL_FLOAT, 0, box_normals_.data());
  gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(box_indices_.size()), GL_UNSIGNED_INT,
                  box_indices_.data());
}

void Renderer::drawShape(const Shape& shape) {
  const GlApi& gl = *gl_;
  const auto model = modelMatrix(shape);
  gl.PushMatrix();
  gl.MultMatrixd(model.data());
  switch (shape.kind) {
    case Shape::Box:
      drawBox(shape.size);
      break;
    case Shape::Capsule:
      drawRound(capsule_, shape.size[0], shape.size[1] / 2);
      break;
    case Shape::Sphere:
      drawRound(sphere_, shape.size[0], 0);
      break;
  }
  gl.PopMatrix();
}

Image Renderer::render(const Scene& scene, const Camera& camera) {
  validate(scene, camera);
  const GlApi& gl = *gl_;
  const int w = width_ * supersample_, h = height_ * supersample_;
  // Another renderer on this thread may have taken the current context since the last frame.
  if (!osmesa_->MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
    throw std::runtime_error("render: OSMesa could not bind the frame buffer");
  }
  gl.Viewport(0, 0, w, h);
  gl.ClearColor(kHorizon[0], kHorizon[1], kHorizon[2], 1);
  gl.ClearStencil(0);
  gl.DepthMask(GL_TRUE);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  gl.ShadeModel(GL_SMOOTH);

  const double elevation = std::clamp(camera.elevation, -89.0, 89.0);
  const double half_fov = camera.fov_y * kDegree / 2;
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_LIGHTING);
  // The camera pitches down by its elevation, which lifts the horizon above the image centre.
  drawSky(std::tan(elevation * kDegree) / std::tan(half_fov));

  const Vec3 target = {scene.follow[0] + camera.look_at_offset[0],
                       scene.follow[1] + camera.look_at_offset[1],
                       scene.follow[2] + camera.look_at_offset[2]};
  const Vec3 back = direction(camera.azimuth, elevation);
  const Vec3 eye = {target[0] + camera.distance * back[0], target[1] + camera.distance * back[1],
                    target[2] + camera.distance * back[2]};
  const double ground_radius = std::max(30.0, 12 * camera.distance);
  const double z_near = std::max(0.01, camera.distance * 0.02);
  const double z_far = camera.distance + 1.5 * ground_radius + std::abs(eye[2]);
  const double aspect = static_cast<double>(width_) / height_;
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  const double top = z_near * std::tan(half_fov);
  gl.Frustum(-top * aspect, top * aspect, -top, top, z_near, z_far);
  gl.MatrixMode(GL_MODELVIEW);
  const auto view = lookAt(eye, target);
  gl.LoadMatrixd(view.data());

  // The key light sits beside and above the camera so the visible faces are lit and the
  // shadow falls behind the robot where the camera sees it.
  const Vec3 to_key = direction(camera.azimuth + 35, 55);
  const Vec3 to_fill = direction(camera.azimuth - 120, 25);
  const GLfloat key_position[4] = {float(to_key[0]), float(to_key[1]), float(to_key[2]), 0};
  const GLfloat fill_position[4] = {float(to_fill[0]), float(to_fill[1]), float(to_fill[2]), 0};
  const GLfloat key_diffuse[4] = {0.72f, 0.70f, 0.66f, 1};
  const GLfloat fill_diffuse[4] = {0.22f, 0.25f, 0.30f, 1};
  const GLfloat white[4] = {1, 1, 1, 1};
  const GLfloat black[4] = {0, 0, 0, 1};
  const GLfloat ambient[4] = {0.30f, 0.31f, 0.34f, 1};
  gl.Lightfv(GL_LIGHT0, GL_POSITION, key_position);
  gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  gl.Lightfv(GL_LIGHT0, GL_SPECULAR, white);
  gl.Lightfv(GL_LIGHT0, GL_AMBIENT, black);
  gl.Lightfv(GL_LIGHT1, GL_POSITION, fill_position);
  gl.Lightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  gl.Lightfv(GL_LIGHT1, GL_SPECULAR, black);
  gl.Lightfv(GL_LIGHT1, GL_AMBIENT, black);
  gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  gl.LightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
  gl.Enable(GL_LIGHT0);
  gl.Enable(GL_LIGHT1);

  // Fog fades the ground's edge into the horizon colour, hiding where the plane ends.
  gl.Enable(GL_FOG);
  gl.Fogi(GL_FOG_MODE, GL_LINEAR);
  const GLfloat fog_color[4] = {kHorizon[0], kHorizon[1], kHorizon[2], 1};
  gl.Fogfv(GL_FOG_COLOR, fog_color);
  gl.Fogf(GL_FOG_START, static_cast<float>(0.25 * ground_radius));
  gl.Fogf(GL_FOG_END, static_cast<float>(0.95 * ground_radius));
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  drawGround(scene, ground_radius);

  // Drawn over the ground without depth so it cannot z-fight; the stencil lets each pixel
  // darken once however many shapes overlap in the shadow.
  gl.Disable(GL_FOG);
  gl.Disable(GL_DEPTH_TEST);
  gl.DepthMask(GL_FALSE);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.Enable(GL_STENCIL_TEST);
  gl.StencilFunc(GL_EQUAL, 0, 0xff);
  gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  gl.Color4f(0.05f, 0.06f, 0.10f, 0.42f);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_NORMAL_ARRAY);
  // Shapes are closed with counter-clockwise fronts. Flattened, the faces towards the light
  // and the faces away from it each cover the whole shadow, so culling keeps it intact too.
  gl.Enable(GL_CULL_FACE);
  const auto flatten = shadowMatrix(to_key);
  gl.PushMatrix();
  gl.MultMatrixd(flatten.data());
  for (const Shape& shape : scene.shapes) drawShape(shape);
  gl.PopMatrix();
  gl.Disable(GL_STENCIL_TEST);
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);

  gl.Enable(GL_DEPTH_TEST);
  gl.Enable(GL_FOG);
  gl.Enable(GL_LIGHTING);
  // Normals stay unit length (sizes are baked into vertices), but rotations from an engine
  // may be slightly non-orthonormal.
  gl.Enable(GL_NORMALIZE);
  for (const Shape& shape : scene.shapes) {
    const GLfloat color[4] = {shape.color[0], shape.color[1], shape.color[2], 1};
    const float shine = shape.kind == Shape::Box ? 0.08f : 0.25f;
    const GLfloat specular[4] = {shine, shine, shine, 1};
    gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, color);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
    gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
    drawShape(shape);
  }
  gl.Disable(GL_CULL_FACE);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.Disable(GL_LIGHTING);
  gl.Disable(GL_FOG);
  gl.Finish();

  // OSMesa's buffer runs bottom to top; the image runs top to bottom.
  Image image{width_, height_, std::vector<uint8_t>(static_cast<size_t>(width_) * height_ * 4)};
  const int ss = supersample_;
  const int area = ss * ss;
  for (int y = 0; y < height_; ++y) {
    uint8_t* out = &image.rgba[static_cast<size_t>(y) * width_ * 4];
    if (ss == 1) {
      std::memcpy(out, &buffer_[static_cast<size_t>(h - 1 - y) * w * 4],
                  static_cast<size_t>(w) * 4);
      for (int x = 0; x < width_; ++x) out[4 * x + 3] = 255;
      continue;
    }
    for (int x = 0; x < width_; ++x, out += 4) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < ss; ++dy) {
        const int row = h - 1 - (y * ss + dy);
        const uint8_t* in = &buffer_[(static_cast<size_t>(row) * w + x * ss) * 4];
        for (int dx = 0; dx < ss; ++dx, in += 4) {
          sum[0] += in[0];
          sum[1] += in[1];
          sum[2] += in[2];
        }
      }
      for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>((sum[c] + area / 2) / area);
      out[3] = 255;
    }
  }
  return image;
}

}  // namespace skygraph::render
