// The VTK side of viz/: a display without an X server, the scene drawn from
// the snapshot's triangles, and project() agreeing with what VTK draws.
#include <gtest/gtest.h>

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cstdlib>
#include <filesystem>

#include "sim/loader.hpp"
#include "viz/headless.hpp"
#include "viz/offscreen.hpp"
#include "viz/scene_view.hpp"
#include "viz/snapshot.hpp"
#include "sim/step.hpp"

using namespace ava;
using namespace ava::viz;

namespace {

Scenario one_box() {
  return load_scenario_text(R"(
ava: 1
settings: {frame_rate: 30, duration: 1}
world:
  figures:
    - {name: post, shape: box, size: [0.4, 0.4, 2.0], position: [3, 4, 0], color: [0.9, 0.1, 0.1]}
    - {name: slab, shape: box, size: [1, 1, 0.2], position: [-3, -2, 0], color: [0.1, 0.9, 0.1]}
agents:
  - {name: stanley, position: [0, -5], heading: 0, seed: 1}
requests: []
)",
                            "test.yaml");
}

}  // namespace

TEST(XDisplay, StartsAPrivateXvfbWhenThereIsNoDisplayAndEndsIt) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr) << "tests run with DISPLAY unset";
  std::string name;
  {
    XDisplay d = XDisplay::acquire();
    EXPECT_TRUE(d.is_private());
    name = d.name();
    ASSERT_NE(std::getenv("DISPLAY"), nullptr);
    EXPECT_EQ(name, std::getenv("DISPLAY"));
    EXPECT_TRUE(XDisplay::answers(name));
  }
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr) << "DISPLAY restored";
  EXPECT_FALSE(XDisplay::answers(name)) << "the private Xvfb ended with its owner";
}

TEST(XDisplay, SaysWhichPackageToInstallWhenXvfbIsMissing) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  try {
    XDisplay::acquire();
    ADD_FAILURE() << "expected DisplayError";
  } catch (const DisplayError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("apt install xvfb"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line";
  }
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
}

TEST(SceneView, ProjectAgreesWithWhatVtkDraws) {
  const Scenario sc = one_box();
  const auto meshes = build_scene_meshes(sc);
  XDisplay d = XDisplay::acquire();
  const int w = 640, h = 360;
  auto win = make_offscreen_window(d, w, h);
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  win->AddRenderer(ren);
  SceneActors actors(sc, meshes);
  actors.add_to(ren);
  const ViewCamera cam = default_camera(sc, meshes);
  apply(cam, ren->GetActiveCamera());
  const Image img = capture(win);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  // Each box's red/green pixels centre where project() puts its middle.
  for (const auto& [name, mid, red] : {std::tuple{"post", Vec3(3, 4, 1.0), true}, std::tuple{"slab", Vec3(-3, -2, 0.1), false}}) {
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::uint8_t* p = img.at(x, y);
        const bool hit = red ? (p[0] > 2 * p[1] + 20 && p[0] > 2 * p[2] + 20) : (p[1] > 2 * p[0] + 20 && p[1] > 2 * p[2] + 20);
        if (hit) sx += x, sy += y, ++n;
      }
    ASSERT_GT(n, 20) << name << " is drawn";
    double px, py;
    ASSERT_TRUE(project(cam, w, h, mid, px, py));
    EXPECT_NEAR(sx / n, px, 4.0) << name;
    EXPECT_NEAR(sy / n, py, 6.0) << name;
  }
}

TEST(SceneView, GroundCoversEveryFigureAndTheAgentsStartCameraLooksAlongTheHeading) {
  const Scenario sc = one_box();
  const auto meshes = build_scene_meshes(sc);
  const auto g = ground_extent(sc, meshes);
  EXPECT_LE(g[0], -3.5 - 2.0 + 1e-9);
  EXPECT_GE(g[3], 4.2 + 2.0 - 1e-9);
  const ViewCamera c = agent_start_camera(sc, 0, 1000, 400);
  EXPECT_NEAR(c.position.x(), 0.0, 1e-9);
  EXPECT_GT(c.focal_point.y(), c.position.y()) << "heading 0 looks along +y";
  double x, y;
  ASSERT_TRUE(project(c, 1000, 400, Vec3(0, 10, c.position.z()), x, y));
  EXPECT_NEAR(x, 500, 1e-6);
  EXPECT_NEAR(y, 200, 1e-6);
}

// The report renders agent's-eye insets with OSMesa (dlopen'd, deep-bound)
// between VTK renders through X's libGL: both must keep working in one process.
TEST(SceneView, OsmesaSnapshotsAndVtkWindowsShareAProcess) {
  const Scenario sc = one_box();
  const auto meshes = build_scene_meshes(sc);
  XDisplay d = XDisplay::acquire();
  SnapshotRenderer snap_renderer(sc, 320, 128);
  const SimState st = make_state(sc, 1);
  Camera cam;
  cam.eye = Vec3(0, -5, 1.6);
  cam.forward = (Vec3(3, 4, 1) - cam.eye).normalized();
  cam.h_fov_deg = 60;
  cam.width = 320;
  cam.height = 128;
  auto red_pixels = [](const std::uint8_t* px, std::size_t n, int stride) {
    int count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = px + i * stride;
      count += p[0] > 2 * p[1] + 20 && p[0] > 2 * p[2] + 20;
    }
    return count;
  };
  Snapshot before;
  snap_renderer.render(sc, st, cam, sc.agents[0].figure, before);
  auto win = make_offscreen_window(d, 320, 180);
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  win->AddRenderer(ren);
  SceneActors actors(sc, meshes);
  actors.add_to(ren);
  apply(default_camera(sc, meshes), ren->GetActiveCamera());
  const Image img = capture(win);
  Snapshot after;
  snap_renderer.render(sc, st, cam, sc.agents[0].figure, after);
  const int r_before = red_pixels(before.rgba.data(), before.rgba.size() / 4, 4);
  EXPECT_GT(r_before, 100) << "the post fills the middle of the snapshot";
  EXPECT_EQ(red_pixels(after.rgba.data(), after.rgba.size() / 4, 4), r_before) << "OSMesa unchanged by VTK's GL";
  EXPECT_GT(red_pixels(img.rgb.data(), img.rgb.size() / 3, 3), 20) << "VTK drew the post";
}
