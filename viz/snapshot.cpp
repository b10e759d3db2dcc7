#include "viz/snapshot.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <stdexcept>

#include "viz/osmesa_gl.hpp"

namespace ava::viz {
namespace {

constexpr float kAmbient = 0.5f;                    ///< documented in snapshot.hpp
constexpr float kDiffuse = 0.5f;
constexpr float kLightDir[3] = {0.3f, -0.4f, 1.0f};  ///< towards the light, world

double tan_half(double deg) { return std::tan(0.5 * deg * kRadPerDeg); }

}  // namespace

void Camera::basis(Vec3& right, Vec3& up) const {
  Vec3 r = forward.cross(Vec3::UnitZ());
  if (r.squaredNorm() < 1e-12) r = forward.cross(Vec3::UnitY());
  right = r.normalized();
  up = right.cross(forward).normalized();
}

double Camera::v_fov_deg() const {
  return 2.0 * std::atan(tan_half(h_fov_deg) * height / width) * kDegPerRad;
}

Vec3 Camera::ray(double x, double y) const {
  Vec3 right, up;
  basis(right, up);
  const double px = (2.0 * (x + 0.5) / width - 1.0) * tan_half(h_fov_deg);
  const double py = (1.0 - 2.0 * (y + 0.5) / height) * tan_half(v_fov_deg());
  return (forward + px * right + py * up).normalized();
}

bool Camera::project(const Vec3& p, double& x, double& y) const {
  Vec3 right, up;
  basis(right, up);
  const Vec3 d = p - eye;
  const double z = d.dot(forward);
  if (z <= near_m) return false;
  x = (d.dot(right) / z / tan_half(h_fov_deg) + 1.0) * 0.5 * width - 0.5;
  y = (1.0 - d.dot(up) / z / tan_half(v_fov_deg())) * 0.5 * height - 0.5;
  return true;
}

double Snapshot::distance(int x, int y, double d) const {
  if (d >= 1.0) return std::numeric_limits<double>::infinity();
  // Window depth to eye-space z, then to distance along the pixel's ray.
  const double n = camera.near_m, f = camera.far_m;
  const double z = 2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n));
  const double px = (2.0 * (x + 0.5) / width - 1.0) * tan_half(camera.h_fov_deg);
  const double py = (1.0 - 2.0 * (y + 0.5) / height) * tan_half(camera.v_fov_deg());
  return z * std::sqrt(1.0 + px * px + py * py);
}

Vec3 Snapshot::point_at(int x, int y) const {
  return camera.eye + distance(x, y, depth[static_cast<std::size_t>(y) * width + x]) * camera.ray(x, y);
}

Vec3 SnapshotRenderer::point_at(const Snapshot& snap, int x, int y) const {
  // The context still holds the id pass, whose depth is the figures' alone.
  float d = 1.0f;
  gl_->ReadPixels(x, height_ - 1 - y, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &d);
  return snap.camera.eye + snap.distance(x, y, d) * snap.camera.ray(x, y);
}

SnapshotRenderer::SnapshotRenderer(const Scenario& sc, int width, int height)
    : gl_(OsmesaGl::load()), width_(width), height_(height), meshes_(build_scene_meshes(sc)) {
  ctx_ = gl_->CreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx_) throw std::runtime_error("OSMesa could not create a rendering context");
  id_buf_.resize(static_cast<std::size_t>(width) * height * 4);
  depth_rows_.resize(static_cast<std::size_t>(width) * height);
  if (!gl_->MakeCurrent(ctx_, id_buf_.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("OSMesa could not bind a " + std::to_string(width) + "x" + std::to_string(height) +
                             " buffer");
  gl_->PixelStore(OSMESA_Y_UP, 0);  // rows top to bottom, as images are stored
}

SnapshotRenderer::~SnapshotRenderer() {
  if (ctx_) gl_->DestroyContext(ctx_);
}

void SnapshotRenderer::draw(const Scenario& sc, const SimState& st, const Camera& cam, int skip, Pass pass,
                            Snapshot& out) {
  const OsmesaGl& gl = *gl_;
  const bool ids = pass == Pass::Id;
  const bool alpha_ids = pass == Pass::ColourAndAlphaId;
  if (!gl.MakeCurrent(ctx_, ids ? id_buf_.data() : out.rgba.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesa could not bind its buffer");
  gl.PixelStore(OSMESA_Y_UP, 0);
  gl.Viewport(0, 0, width_, height_);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Disable(GL_DITHER);  // ids must come back exactly
  gl.Disable(GL_CULL_FACE);
  const Color& sky = sc.settings.sky;
  if (ids) gl.ClearColor(0, 0, 0, 1);
  else gl.ClearColor(static_cast<float>(sky.r), static_cast<float>(sky.g), static_cast<float>(sky.b), 0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!ids) {
    // The ground colour below the horizon: with the camera's up in the
    // vertical plane a row is wholly above or below it (dir.z = forward.z +
    // py * up.z), so a scissored clear of the rows below does it.
    Vec3 r, u;
    cam.basis(r, u);
    const double tv = tan_half(cam.v_fov_deg());
    int below = 0;  // rows from the bottom (GL counts upward)
    for (int gy = 0; gy < height_; ++gy) {
      const double py = (2.0 * (gy + 0.5) / height_ - 1.0) * tv;
      if (cam.forward.z() + py * u.z() < 0.0) below = gy + 1;
    }
    if (below > 0) {
      const Color& g = sc.settings.ground;
      gl.Enable(GL_SCISSOR_TEST);
      gl.Scissor(0, 0, width_, below);
      gl.ClearColor(static_cast<float>(g.r), static_cast<float>(g.g), static_cast<float>(g.b), 0);
      gl.Clear(GL_COLOR_BUFFER_BIT);
      gl.Disable(GL_SCISSOR_TEST);
    }
  }

  const glm::mat4 proj = glm::perspective(static_cast<float>(cam.v_fov_deg() * kRadPerDeg),
                                          static_cast<float>(width_) / static_cast<float>(height_),
                                          static_cast<float>(cam.near_m), static_cast<float>(cam.far_m));
  const glm::vec3 eye(cam.eye.x(), cam.eye.y(), cam.eye.z());
  const glm::vec3 fwd(cam.forward.x(), cam.forward.y(), cam.forward.z());
  Vec3 right, up;
  cam.basis(right, up);
  const glm::mat4 view = glm::lookAt(eye, eye + fwd, glm::vec3(up.x(), up.y(), up.z()));
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadMatrixf(glm::value_ptr(proj));
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadMatrixf(glm::value_ptr(view));

  if (ids) {
    gl.Disable(GL_LIGHTING);
    gl.ShadeModel(GL_FLAT);
  } else {
    gl.ShadeModel(GL_SMOOTH);
    gl.Enable(GL_LIGHTING);
    gl.Enable(GL_LIGHT0);
    const float ambient[4] = {kAmbient, kAmbient, kAmbient, 1};
    const float none[4] = {0, 0, 0, 1};
    const float diffuse[4] = {kDiffuse, kDiffuse, kDiffuse, 1};
    const float two_side[1] = {1};
    gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    gl.LightModelfv(GL_LIGHT_MODEL_TWO_SIDE, two_side);
    gl.Lightfv(GL_LIGHT0, GL_AMBIENT, none);
    gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    gl.Lightfv(GL_LIGHT0, GL_SPECULAR, none);
    const float dir[4] = {kLightDir[0], kLightDir[1], kLightDir[2], 0};  // set under the view matrix: world
    gl.Lightfv(GL_LIGHT0, GL_POSITION, dir);
    gl.Enable(GL_COLOR_MATERIAL);
    gl.ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  }
  gl.EnableClientState(GL_VERTEX_ARRAY);
  if (!ids) gl.EnableClientState(GL_NORMAL_ARRAY);
  int drawn = 0;
  for (std::size_t i = 0; i < sc.figures.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const TriMesh& m = meshes_[i];
    const FigureRuntime& r = st.figures[i];
    const glm::mat4 model = glm::rotate(
        glm::translate(glm::mat4(1.0f), glm::vec3(r.position.x(), r.position.y(), r.position.z())),
        static_cast<float>(r.yaw_deg * kRadPerDeg), glm::vec3(0, 0, 1));
    gl.PushMatrix();
    gl.MultMatrixf(glm::value_ptr(model));
    if (ids) {
      const std::uint32_t code = static_cast<std::uint32_t>(i) + 1;  // 0 is the background
      gl.Color3ub(code & 0xff, (code >> 8) & 0xff, (code >> 16) & 0xff);
    } else {
      const Color& c = sc.figures[i].color;
      const float a = alpha_ids ? static_cast<float>(i + 1) / 255.0f : 1.0f;  // the id, exact in 8 bits
      gl.Color4f(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), a);
      gl.NormalPointer(GL_FLOAT, 0, m.normals.data());
    }
    gl.VertexPointer(3, GL_FLOAT, 0, m.positions.data());
    gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(m.indices.size()), GL_UNSIGNED_INT, m.indices.data());
    gl.PopMatrix();
    ++drawn;
  }
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Finish();
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering the snapshot");
  if (!ids) out.figures_drawn = drawn;
}

void SnapshotRenderer::render(const Scenario& sc, const SimState& st, const Camera& cam, int skip, Snapshot& out,
                              bool full_depth) {
  if (cam.width != width_ || cam.height != height_)
    throw std::invalid_argument("camera size differs from the renderer's");
  out.width = width_;
  out.height = height_;
  out.camera = cam;
  out.rgba.resize(id_buf_.size());
  out.id.resize(depth_rows_.size());
  const bool alpha_ids = sc.figures.size() <= 255;
  if (alpha_ids) {
    draw(sc, st, cam, skip, Pass::ColourAndAlphaId, out);
  } else {
    draw(sc, st, cam, skip, Pass::Colour, out);
    draw(sc, st, cam, skip, Pass::Id, out);
  }
  // Ids out of alpha (or the id pass); alpha is left as it is (PNGs are written as RGB).
  if (alpha_ids) {
    const std::uint8_t* p = out.rgba.data();
    std::int32_t* id = out.id.data();
    for (std::size_t i = 0, n = out.id.size(); i < n; ++i) id[i] = static_cast<std::int32_t>(p[4 * i + 3]) - 1;
  } else {
    for (std::size_t i = 0; i < out.id.size(); ++i) {
      const std::uint8_t* c = &id_buf_[4 * i];
      out.id[i] = static_cast<std::int32_t>(c[0] | (c[1] << 8) | (c[2] << 16)) - 1;
    }
  }
  if (!full_depth) {
    out.depth.clear();
    return;
  }
  gl_->ReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, depth_rows_.data());
  out.depth.resize(depth_rows_.size());
  // GL reads depth bottom row first.
  for (int y = 0; y < height_; ++y)
    std::memcpy(&out.depth[static_cast<std::size_t>(y) * width_],
                &depth_rows_[static_cast<std::size_t>(height_ - 1 - y) * width_], sizeof(float) * width_);
}

}  // namespace ava::viz
