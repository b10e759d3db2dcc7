// The eye-behaviour nets (seed Table 4.1) on small scenarios whose answer is
// known from the model's definition: memory-uncertainty intervals, limit and
// duration conditions, locomotion thresholds and terrain, LimitNets, search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "run_fixture.hpp"
#include "sim/geometry.hpp"
#include "sim/nets.hpp"
#include "sim/world.hpp"

using namespace ava;
using namespace ava::testing;

namespace {

/// Frames at which `name` newly appears on the agent's IntentionList.
std::vector<std::int64_t> post_frames(const RunResult& r, const std::string& name, int agent = 0) {
  std::vector<std::int64_t> out;
  bool was = false;
  for (const auto& f : r.frames) {
    if (f.agent != agent) continue;
    const bool is = contains(f.intention, name);
    if (is && !was) out.push_back(f.frame);
    was = is;
  }
  return out;
}

/// Frames at which the memory model samples a site (sim/nets.hpp): the first frame
/// of a stay of the line of sight on it (`on(frame)`), and again each `threshold`
/// frames while the stay lasts.
template <class On>
std::vector<std::int64_t> sample_frames(const RunResult& r, On on, std::int64_t threshold, int agent = 0) {
  std::vector<std::int64_t> out;
  bool was = false;
  for (const auto& f : r.frames) {
    if (f.agent != agent) continue;
    const bool is = on(f);
    if (is && (!was || f.frame - out.back() >= threshold)) out.push_back(f.frame);
    was = is;
  }
  return out;
}

/// (post frame, frames since the last sample of `name`, which lies at `where`): the
/// memory of a site is as old as its last sample, taken when the line of sight passes
/// within the foveal radius (2.5 deg) of it outside a saccade.
std::vector<std::pair<std::int64_t, std::int64_t>> repost_gaps(const RunResult& r, const std::string& name,
                                                                const Vec3& where, std::int64_t threshold,
                                                                int agent = 0) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  const auto on = [&](const FrameView& f) {
    return f.phase != GazePhase::Saccade && angle_between_deg(where - f.eye, f.gaze) <= 2.5;
  };
  const auto samples = sample_frames(r, on, threshold, agent);
  for (std::int64_t p : post_frames(r, name, agent)) {
    std::int64_t last = -1;
    for (std::int64_t e : samples)
      if (e < p) last = e;
    if (last >= 0) out.emplace_back(p, p - last);
  }
  return out;
}

/// Where the base world's lamp bulb is (static).
Vec3 bulb(const Scenario& sc, const RunResult& r) { return r.final_state.site_world[*sc.find_site("lamp.bulb")]; }

/// Frames before a monitored site falls due that its net posts it: monitor_lead_s
/// (0.25 s), at most half the threshold, at 30 Hz; the post is the first whole frame.
std::int64_t posted_after(std::int64_t threshold_frames) {
  const double lead = std::min(0.25, 0.5 * threshold_frames / 30.0) * 30.0;
  return static_cast<std::int64_t>(std::ceil(threshold_frames - lead - 1e-9));
}

std::vector<Fix> fixations_on(const RunResult& r, const std::string& target, int agent = 0) {
  std::vector<Fix> out;
  for (const auto& f : r.of(agent))
    if (f.target == target) out.push_back(f);
  return out;
}

const char* kFixedTiming = "  model: {latency_cv: 0}\n";

}  // namespace

TEST(MonitorNet, PostsWhenTheMemoryUncertaintyThresholdIsReached) {
  const Scenario sc = load(base_world("", ", distractibility: 0", kFixedTiming) +
                           "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 60}\n");
  const RunResult r = run(sc, 1);
  EXPECT_GE(fixations_on(r, "lamp.bulb").size(), 3u);
  EXPECT_EQ(post_frames(r, "lamp.bulb").front(), 0);  // unseen at the start: posted at once
  // Every later post comes `threshold` frames after the last sample (the glance's first
  // frame), less the lead that lets the glance land on time: 60 - 7.5 -> 53 frames.
  const auto gaps = repost_gaps(r, "lamp.bulb", bulb(sc, r), 60);
  ASSERT_GE(gaps.size(), 3u);
  for (const auto& [frame, gap] : gaps) EXPECT_EQ(gap, posted_after(60)) << "post at frame " << frame;
}

TEST(MonitorNet, LimitConditionShortensTheThreshold) {
  // The lamp turns yellow at 5 s: from then on the threshold is 20 frames.
  const Scenario sc = load(base_world("", ", distractibility: 0", kFixedTiming) +
                           "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 75, "
                           "limit: 'state(lamp) == \"yellow\"', limit_threshold: 20}\n");
  const RunResult r = run(sc, 1);
  int before = 0, after = 0;
  for (const auto& [frame, gap] : repost_gaps(r, "lamp.bulb", bulb(sc, r), 20)) {
    if (frame < 150) {
      EXPECT_EQ(gap, posted_after(75));
      ++before;
    } else if (frame - gap >= 150) {
      // Due while the eyes still stay on it, it is posted once they have left (the nets
      // see the line of sight of the frame before).
      const FrameView& due = r.at(frame - gap + posted_after(20) - 1);
      const bool stayed = angle_between_deg(bulb(sc, r) - due.eye, due.gaze) <= 2.5;
      if (!stayed) EXPECT_EQ(gap, posted_after(20)) << "post at " << frame;
      else EXPECT_GT(gap, posted_after(20)) << "post at " << frame;
      ++after;
    }
  }
  EXPECT_GE(before, 1);
  EXPECT_GE(after, 3);  // the limit makes glances far more frequent
}

TEST(MonitorNet, LimitMonitorAttendsOnlyAtTheLimit) {
  const Scenario sc = load(base_world("", ", distractibility: 0", kFixedTiming) +
                           "requests:\n  - {action: limit monitor, object: lamp, sites: [bulb], "
                           "limit: 'state(lamp) == \"yellow\"', threshold: 30}\n");
  const RunResult r = run(sc, 1);
  const auto posts = post_frames(r, "lamp.bulb");
  ASSERT_FALSE(posts.empty());
  EXPECT_EQ(posts.front(), 150);  // yellow from 5 s = frame 150
}

TEST(MonitorNet, RunsOnlyWhileItsDurationConditionHolds) {
  const Scenario sc = load(base_world("", ", distractibility: 0", kFixedTiming) +
                           "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 30, "
                           "duration: 'time >= 2 and time < 6'}\n");
  const RunResult r = run(sc, 1);
  const auto posts = post_frames(r, "lamp.bulb");
  ASSERT_GE(posts.size(), 2u);
  EXPECT_EQ(posts.front(), 60);
  EXPECT_LT(posts.back(), 180);
  // Done when the condition stopped holding.
  EXPECT_EQ(r.final_state.requests[0], RequestPhase::Done);
}

TEST(LocomotionNet, GlancesAtTheGoalEvery100FramesAndTheGroundEvery200) {
  // The flag has the ground's colour, so spontaneous looking leaves it to the net.
  const Scenario sc = load(base_world("    - {name: flag, shape: box, size: [0.5, 0.5, 2], position: [0, 80, 0], "
                                      "color: [0.45, 0.5, 0.4]}\n",
                                      ", distractibility: 0", "  duration: 30\n  model: {latency_cv: 0}\n") +
                           "requests:\n  - {action: walk, goal: flag}\n");
  const RunResult r = run(sc, 1);
  // Posted 100 frames after its last sample (not while it is being looked at: then it
  // is sampled again where it is).
  EXPECT_EQ(post_frames(r, "flag").front(), 0);
  const auto goal = repost_gaps(r, "flag", figure_centre(sc, r.final_state, *sc.find_figure("flag")), 100);
  int checked = 0;
  for (const auto& [frame, gap] : goal) {
    EXPECT_EQ(gap, 100) << "post at " << frame;
    ++checked;
  }
  EXPECT_GE(checked, 1);
  const auto ground_posts = post_frames(r, "ground");
  ASSERT_GE(ground_posts.size(), 3u);
  EXPECT_EQ(ground_posts.front(), 200);  // the agent knows the ground it starts on
  std::vector<Fix> ground;
  // Glances at the ground ahead (a refixation, issue 10, is a fixed point nearby).
  for (const auto& f : r.of(0))
    if (f.source == "LocomotionNet" && f.kind == "point" && !f.refixation) ground.push_back(f);
  ASSERT_GE(ground.size(), 3u);
  for (const Fix& g : ground) {
    EXPECT_LT(g.point.z(), 0.01);  // a point on the ground ...
    // ... about two steps ahead of the feet, travelling with them.
    EXPECT_NEAR((g.point - r.at(g.start - 1).feet).norm(), 1.5, 1.3 / 30 + 1e-6);
  }
  // Each post comes 200 frames after the last sample of the ground: the first frame of a
  // stay whose line of sight meets the ground within 4 m of the feet (the memory follows
  // where the eyes really point), and each 200 frames while it lasts.
  const auto on_ground = [](const FrameView& f) {
    if (f.phase == GazePhase::Saccade || f.gaze.z() >= -1e-6) return false;
    const Vec3 g = f.eye - (f.eye.z() / f.gaze.z()) * f.gaze;
    return std::hypot(g.x() - f.feet.x(), g.y() - f.feet.y()) < 4.0;
  };
  const auto samples = sample_frames(r, on_ground, 200);
  for (std::size_t k = 1; k < ground_posts.size(); ++k) {
    std::int64_t last = -1;
    for (std::int64_t e : samples)
      if (e < ground_posts[k]) last = e;
    ASSERT_GE(last, 0);
    EXPECT_EQ(ground_posts[k] - last, 200) << "post at " << ground_posts[k];
  }
}

TEST(LocomotionNet, SlipperyGroundIsGlancedAtMoreOften) {
  const std::string world =
      base_world("    - {name: flag, shape: box, size: [0.5, 0.5, 2], position: [0, 80, 0], color: [1, 0, 0]}\n",
                 ", distractibility: 0", "  duration: 20\n  model: {latency_cv: 0}\n");
  const std::string terrain =
      "  regions:\n    - {name: ice, box: [[-5, -5], [5, 100]]}\n  terrain:\n    - {name: ice_patch, kind: slippery, "
      "region: ice}\n";
  // Terrain goes under world:, before agents:.
  std::string yaml = world;
  yaml.insert(yaml.find("agents:"), terrain);
  const RunResult slippery = run(load(yaml + "requests:\n  - {action: walk, goal: flag}\n"), 1);
  const RunResult dry = run(load(world + "requests:\n  - {action: walk, goal: flag}\n"), 1);
  const auto count_ground = [](const RunResult& r) {
    int n = 0;
    for (const auto& f : r.of(0)) n += f.source == "LocomotionNet" && f.kind == "point" && !f.refixation;
    return n;
  };
  EXPECT_EQ(post_frames(slippery, "ground").front(), 50);  // slippery_ground_threshold_frames
  EXPECT_GE(count_ground(slippery), 3 * count_ground(dry));
}

TEST(LimitNet, AvoidFiguresAreAttendedOnlyWithinOneMetre) {
  const Scenario sc =
      load(base_world("    - {name: flag, shape: box, size: [0.5, 0.5, 2], position: [0, 30, 0], color: [1, 0, 0]}\n"
                      "    - {name: toy, shape: sphere, radius: 0.15, position: [0.9, 10, 0.15], color: [0, 0, 1]}\n",
                      ", distractibility: 0", "  duration: 15\n") +
           "requests:\n  - {action: walk, goal: flag, avoid: [toy]}\n");
  const RunResult r = run(sc, 1);
  const auto posts = post_frames(r, "toy");
  ASSERT_FALSE(posts.empty());
  // Edge-to-edge distance (the feet of that frame: the motor moves them before the world pass).
  const auto edge = [&](std::int64_t frame) {
    const Vec3 feet = r.at(frame).feet;
    return std::hypot(feet.x() - 0.9, feet.y() - 10) - sc.settings.model.body_radius_m - 0.15;
  };
  // Never posted farther than 1 m; posted on the frame it comes within 1 m
  // unless the agent happens to be looking at it already.
  for (auto p : posts) EXPECT_LT(edge(p), 1.0) << "frame " << p;
  std::int64_t within = -1;
  for (const auto& f : r.frames)
    if (within < 0 && f.frame > 0 && edge(f.frame) < 1.0) within = f.frame;
  ASSERT_GT(within, 0);
  EXPECT_TRUE(contains(r.at(within).intention, "toy") || r.at(within).target == "toy");
  const auto fx = fixations_on(r, "toy");
  EXPECT_TRUE(std::any_of(fx.begin(), fx.end(), [](const Fix& f) { return f.source == "LimitNet"; }));
}

TEST(SearchNet, ProgressivelyMoreAccurateSaccadesThenTheTarget) {
  // The truck 40 degrees to the right, in view: each search saccade leaves
  // search_error_ratio (0.4) of the error, then the truck itself is fixated.
  const double ang = 40.0 * kRadPerDeg;
  const std::string truck = "    - {name: truck, shape: box, size: [2, 2, 2], position: [" +
                            std::to_string(-20 * std::sin(-ang)) + ", " + std::to_string(20 * std::cos(ang)) +
                            ", 0], color: [1, 1, 1]}\n";
  const Scenario sc = load(base_world(truck, ", distractibility: 0",
                                      "  model: {latency_cv: 0, search_noise_deg: 0}\n") +
                           "requests:\n  - {action: search, object: truck}\n");
  const RunResult r = run(sc, 1);
  std::vector<Fix> fx;
  for (const auto& f : r.of(0))
    if (f.source == "SearchNet" && !f.refixation) fx.push_back(f);
  ASSERT_GE(fx.size(), 3u);
  EXPECT_EQ(fx.back().kind, "figure");
  EXPECT_EQ(fx.back().target, "truck");
  const Vec3 eye(0, 0, sc.agents[0].eye_height_m);
  const Vec3 centre = figure_centre(sc, r.final_state, sc.find_figure("truck").value());
  double prev = 40.0;
  for (std::size_t i = 0; i + 1 < fx.size(); ++i) {
    const double err = angle_between_deg(fx[i].point - eye, centre - eye);
    EXPECT_LT(err, prev) << "search saccade " << i;
    EXPECT_NEAR(err / prev, 0.4, 0.08) << "search saccade " << i;
    prev = err;
  }
  EXPECT_EQ(r.final_state.requests[0], RequestPhase::Done);
}

TEST(SearchNet, ScansWhenTheTargetIsOutOfView) {
  // Behind-left of the agent: out of the 180-degree field at first.
  const Scenario sc =
      load(base_world("    - {name: truck, shape: box, size: [2, 2, 2], position: [-15, -8, 0], color: [1, 1, 1]}\n",
                      ", distractibility: 0") +
           "requests:\n  - {action: search, object: truck}\n");
  const RunResult r = run(sc, 1);
  std::vector<Fix> fx;
  for (const auto& f : r.of(0))
    if (f.source == "SearchNet") fx.push_back(f);
  ASSERT_GE(fx.size(), 2u);
  EXPECT_EQ(fx.back().target, "truck");
  EXPECT_GT(std::abs(fx.front().head_pan) + 1.0, 1.0);  // the first scan turns away from straight ahead
  EXPECT_EQ(r.final_state.requests[0], RequestPhase::Done);
}

TEST(MotionSensor, PostsAfterMoreThanPointFifteenSecondsInThePeriphery) {
  // A ball starts moving at t = 1 s, 30 degrees to the right, 10 m away.
  const Scenario sc = load(base_world("    - name: ball\n      shape: sphere\n      radius: 0.2\n      color: [1, 1, 0]\n"
                                      "      motion: {path: [[5, 8.66, 1], [15, 8.66, 1]], speed: 2, start: 1}\n",
                                      ", distractibility: 0") +
                           "requests: []\n");
  const RunResult r = run(sc, 1);
  std::int64_t first = -1;
  for (const auto& f : r.frames)
    if (first < 0 && contains(f.plist, "ball")) first = f.frame;
  // Moving from frame 31 on (velocities are frame differences): frame 36 is the
  // first 0.15 s (4.5 frames at 30 Hz) after it was first seen moving.
  EXPECT_EQ(first, 36);
}

TEST(MotionSensor, ThresholdIsOneArcminutePerSecondCentrallyAndRisesWithEccentricity) {
  // Seed 4.2.3 (Yarbus 1967) in central vision; 1 + E / E2 (McKee and Nakayama 1984).
  ModelParameters p;
  const double arcmin = kRadPerDeg / 60.0;
  EXPECT_NEAR(motion_threshold_rad_s(p, 0.0), 1.0 * arcmin, 1e-15);
  EXPECT_NEAR(motion_threshold_rad_s(p, 20.0), (1.0 + 20.0 / p.motion_eccentricity_e2_deg) * arcmin, 1e-15);
  EXPECT_GT(motion_threshold_rad_s(p, 60.0), 20.0 * motion_threshold_rad_s(p, 0.0));
}

TEST(MotionSensor, IgnoresPeripheralMotionBelowItsEccentricThreshold) {
  // A bare world: the eyes go only to the lamp ahead (the ball has the ground's colour, so
  // spontaneous looking leaves it alone). The ball, 10 m away and about 60 deg off the line
  // of sight, moves across it: seen from the eye it sweeps 0.0866 v rad/s, so 0.05 m/s is
  // ~15 arcmin/s, below the ~31 arcmin/s threshold there; 0.3 m/s is ~90 arcmin/s, above it.
  auto first_post = [](double speed) {
    const std::string yaml =
        "ava: 1\nsettings: {frame_rate: 30, duration: 10, ground_color: [0.45, 0.5, 0.4]}\nworld:\n  figures:\n"
        "    - {name: floor, shape: plane, size: [100, 100], position: [0, 0, 0], color: [0.45, 0.5, 0.4]}\n"
        "    - {name: lamp, shape: box, size: [0.3, 0.3, 2], position: [0, 8, 0], color: [0.9, 0.9, 0.1], "
        "sites: {bulb: [0, 0, 1.8]}}\n"
        "    - {name: ball, shape: sphere, radius: 0.2, color: [0.45, 0.5, 0.4], motion: {path: [[8.66, 5, 1], "
        "[8.66, 30, 1]], speed: " + std::to_string(speed) + "}}\n"
        "agents:\n  - {name: al, position: [0, 0], heading: 0, seed: 1, distractibility: 0}\n"
        "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 3}\n";
    const RunResult r = run(load(yaml), 1);
    for (const auto& f : r.frames)
      if (contains(f.plist, "ball")) return f.frame;
    return std::int64_t{-1};
  };
  EXPECT_EQ(first_post(0.05), -1);
  EXPECT_GE(first_post(0.3), 0);
}

TEST(MotionSensor, DoesNotSeeThroughWalls) {
  const Scenario sc = load(base_world("    - {name: wall, shape: box, size: [0.2, 20, 3], position: [5, 5, 0], "
                                      "color: [0.8, 0.8, 0.8]}\n"
                                      "    - name: ball\n      shape: sphere\n      radius: 0.2\n      color: [1, 1, 0]\n"
                                      "      motion: {path: [[8.66, 5, 1], [8.66, 12, 1]], speed: 2}\n",
                                      ", distractibility: 0") +
                           "requests: []\n");
  const RunResult r = run(sc, 1);
  for (const auto& f : r.frames) {
    EXPECT_FALSE(contains(f.plist, "ball")) << "frame " << f.frame;
    EXPECT_NE(f.target, "ball");
  }
}

TEST(TaskQueueManager, SequencedRequestsWaitForTheMotorAndStartEyesOnExpectation) {
  const std::string figs =
      "    - name: bench\n      shape: box\n      size: [1.2, 0.6, 0.8]\n      position: [0, 6, 0]\n"
      "      color: [0.5, 0.3, 0.2]\n      sites: {top: [0, 0, 0.8]}\n";
  auto reach_post = [&](double confidence) {
    const Scenario sc = load(base_world(figs, ", distractibility: 0, confidence: " + std::to_string(confidence)) +
                             "requests:\n  - {action: walk, goal: bench}\n"
                             "  - {action: reach, object: bench, sites: [top]}\n");
    const RunResult r = run(sc, 1);
    const auto posts = post_frames(r, "bench.top");
    return posts.empty() ? std::int64_t{-1} : posts.front();
  };
  const std::int64_t novice = reach_post(0.0), expert = reach_post(1.0);
  ASSERT_GE(novice, 0);
  // Novice: eyes go to the reach site once 90 % of the walk is done; the expert
  // knows where to reach from the start (seed 4.2.6).
  EXPECT_EQ(expert, 0);
  const double walk_s = (6 - 0.3 - 0.45) / 1.3;  // to within stop distance of the bench
  EXPECT_NEAR(novice / 30.0, 0.9 * walk_s, 0.15);
}
