// Fidelity of the logged line of sight (issue 9), over many seeds of every shipped
// scenario: the logs credit only looks the simulated eyes make. Each test prints its
// figures beside the bound and the source it stands on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include "analysis/log.hpp"
#include "sim/geometry.hpp"
#include "sim/headeye.hpp"
#include "sim/loader.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"
#include "sim/world.hpp"
#include "tests/reports/shipped_scenarios.hpp"

namespace fs = std::filesystem;
using namespace ava;
using ava::testing::shipped_scenarios;

namespace {

constexpr int kSeeds = 40;  ///< seeds 1..40 of every shipped scenario

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = [] {
    std::vector<Scenario> v;
    for (const auto& p : shipped_scenarios()) v.push_back(load_scenario(p));
    return v;
  }();
  return all;
}

/// One agent in one frame, as the run showed it, with where the figures were.
struct Sample {
  std::int64_t frame;
  int agent;
  Vec3 feet, eye, gaze;
  double body_heading_deg;
  HeadEyeState he;
  GazePhase phase;
};

struct GazeRun {
  std::vector<Sample> samples;              ///< every frame, every agent
  std::vector<FixationRecord> fixations;
  std::vector<std::vector<Vec3>> centres;   ///< per frame: every figure's centre
  std::vector<std::uint8_t> ever_moved;     ///< per figure
  std::vector<std::vector<NetPhase>> nets;  ///< per frame: every net's phase
  const Sample& at(std::int64_t frame, int agent, int agents) const {
    return samples[static_cast<std::size_t>(frame * agents + agent)];
  }
};

GazeRun run(const Scenario& sc, std::uint64_t seed) {
  GazeRun r;
  r.ever_moved.assign(sc.figures.size(), 0);
  run_scenario(sc, seed, nullptr, [&](const SimState& st, const FrameLog& log) {
    r.fixations.insert(r.fixations.end(), log.fixations.begin(), log.fixations.end());
    if (log.agents.empty()) return;  // the fixations closed at the end
    for (std::size_t i = 0; i < log.agents.size(); ++i) {
      const AgentFrame& f = log.agents[i];
      r.samples.push_back({log.frame, static_cast<int>(i), f.feet, f.eye, f.gaze, f.body_heading_deg, f.he, f.phase});
    }
    std::vector<Vec3> c(st.figures.size());
    for (std::size_t k = 0; k < st.figures.size(); ++k) {
      c[k] = st.figures[k].centre;
      if (st.figures[k].moving) r.ever_moved[k] = 1;
    }
    r.centres.push_back(std::move(c));
    std::vector<NetPhase> n;
    for (const Net& net : st.nets) n.push_back(net.phase);
    r.nets.push_back(std::move(n));
  });
  return r;
}

/// Line of sight within `radius` of the fixation's target: its point, or a figure's surface.
double off_target_deg(const Scenario& sc, const FixationRecord& f, const Vec3& point, const Vec3& figure_pos,
                      const Sample& s) {
  const double to_point = angle_between_deg(s.gaze, point - s.eye);
  if (f.entry.kind != TargetKind::Figure) return to_point;
  PlacedShape shape = placed(sc.figures[f.entry.index], figure_pos);
  if (ray_hit(shape, s.eye, s.gaze, 1e-6, 1e6)) return 0.0;
  const double along = std::max((point - s.eye).dot(s.gaze), 1e-3);
  return std::min(to_point, angle_between_deg(s.gaze, closest_surface_point(shape, s.eye + along * s.gaze) - s.eye));
}

/// The target's position when the fixation's frame was shown (a figure's origin for its shape).
bool static_target(const Scenario& sc, const GazeRun& r, const FixationRecord& f) {
  const int fig = f.entry.kind == TargetKind::Site ? sc.sites[f.entry.index].figure : f.landed;
  if (f.entry.travels_with_agent()) return false;  // the ground ahead moves with the walker
  return fig < 0 || !r.ever_moved[fig];
}

}  // namespace

TEST(FidelityGaze, LineOfSightRebuiltFromTheLoggedAngles) {
  // frames.csv's eye and gaze columns follow from its angle columns and the documented
  // head geometry (README "The line of sight") to 0.01 deg.
  const fs::path dir = fs::temp_directory_path() / ("ava_fidelity_" + std::to_string(::getpid()));
  double worst_deg = 0.0, worst_eye_m = 0.0;
  long rows = 0;
  for (const Scenario& sc : scenarios()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      fs::remove_all(dir);
      fs::create_directories(dir);
      {
        RunWriter w(sc, dir.string());
        const SimState st = run_scenario(sc, seed, nullptr, [&](const SimState&, const FrameLog& log) { w.on_frame(log); });
        w.commit(st, "object-contrast");
      }
      for (const analysis::FrameRow& f : analysis::read_frames_csv((dir / "frames.csv").string())) {
        const AgentSpec& a = sc.agents[*sc.find_agent(f.agent)];
        BodyPose body{Vec3(f.x, f.y, f.z), f.body_heading_deg, a.eye_height_m, a.ipd_m};
        HeadEyeState he;
        he.head = {f.head_pan_deg, f.head_tilt_deg};
        he.eye[0] = he.eye[1] = {f.eye_pan_deg, f.eye_tilt_deg};
        const Vec3 eye = body.feet + Vec3(0, 0, a.eye_height_m - kNeckBelowEyes_m) +
                         (Eigen::AngleAxisd(rad(f.body_heading_deg + f.head_pan_deg), Vec3::UnitZ()) *
                          Eigen::AngleAxisd(rad(f.head_tilt_deg), Vec3::UnitX())) *
                             Vec3(0, kEyesForward_m, kNeckBelowEyes_m);
        const Vec3 gaze = (Eigen::AngleAxisd(rad(f.body_heading_deg + f.head_pan_deg), Vec3::UnitZ()) *
                           Eigen::AngleAxisd(rad(f.head_tilt_deg), Vec3::UnitX())) *
                          direction_from({f.eye_pan_deg, f.eye_tilt_deg});
        const Vec3 logged_eye(f.eye_x, f.eye_y, f.eye_z), logged_gaze(f.gaze_dx, f.gaze_dy, f.gaze_dz);
        worst_deg = std::max(worst_deg, angle_between_deg(gaze, logged_gaze));
        worst_eye_m = std::max(worst_eye_m, (eye - logged_eye).norm());
        EXPECT_NEAR(logged_gaze.norm(), 1.0, 1e-5);
        ++rows;
      }
    }
  }
  fs::remove_all(dir);
  std::printf("line of sight rebuilt from the angle columns over %ld rows: worst %.4f deg (bound 0.01), eye %.5f m\n",
              rows, worst_deg, worst_eye_m);
  EXPECT_LT(worst_deg, 0.01);
  EXPECT_LT(worst_eye_m, 0.001);
  EXPECT_GT(rows, 10000);
}

TEST(FidelityGaze, FixationsOnStaticTargetsHoldTheLineOfSightOnThem) {
  // Every frame a fixation holds has the line of sight within the foveal radius (half
  // of fov.foveal: 2.5 deg, DELMIA's 5 deg central field) of the target point or surface;
  // bound: at most 1 % of frames off (issue 9, against 14 % of fixations before).
  long frames = 0, off = 0, fixations = 0, at_limit = 0, behind = 0, turned = 0;
  double worst = 0.0;
  for (const Scenario& sc : scenarios()) {
    const int n = static_cast<int>(sc.agents.size());
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const GazeRun r = run(sc, seed);
      for (const FixationRecord& f : r.fixations) {
        const AgentSpec& spec = sc.agents[f.agent];
        const std::int64_t last = std::min<std::int64_t>(f.end_frame, static_cast<std::int64_t>(r.centres.size()));
        for (std::int64_t k = f.start_frame; k < last; ++k) {
          const Sample& s = r.at(k, f.agent, n);
          at_limit += eye_at_limit(s.he, spec.limits);
          if (!static_target(sc, r, f)) continue;
          const int fig = f.entry.kind == TargetKind::Figure ? f.entry.index : -1;
          const double d = off_target_deg(sc, f, f.point, fig >= 0 ? sc.figures[fig].position : Vec3::Zero(), s);
          ++frames;
          worst = std::max(worst, d);
          off += d > 0.5 * spec.fov.foveal_deg + 1e-6;
        }
        if (static_target(sc, r, f)) ++fixations;
        // Fixations on a site or point beyond the reach of eyes and head (115 deg) from the
        // upper body when the saccade began: reached only by turning the trunk or the feet.
        if (f.saccade_start_s >= 0 && f.end_frame > f.start_frame && f.entry.kind != TargetKind::Figure) {
          const std::int64_t k0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(f.saccade_start_s * sc.settings.frame_rate_hz + 1e-9)));
          const Sample& before = r.at(std::min<std::int64_t>(k0, last - 1), f.agent, n);
          const Sample& during = r.at(f.start_frame, f.agent, n);
          const double reach = spec.limits.head_pan_deg + spec.limits.eye_pan_deg + 0.5 * spec.fov.foveal_deg;
          const PanTilt to = pan_tilt_of(f.point - before.eye);
          if (std::abs(to.tilt_deg) < 45.0 && std::abs(wrap_deg(to.pan_deg - before.body_heading_deg)) > reach) {
            ++behind;
            turned += std::abs(wrap_deg(during.body_heading_deg - before.body_heading_deg)) > 0.5;
          }
        }
      }
    }
  }
  const double share = frames ? static_cast<double>(off) / frames : 0.0;
  std::printf("fixation frames on static targets off target: %ld of %ld (%.3f %%, bound 1 %%; worst %.2f deg) in %ld fixations\n",
              off, frames, 100.0 * share, worst, fixations);
  std::printf("fixation frames with an eye at its joint limit: %.3f %% (bound 2 %%)\n",
              100.0 * at_limit / std::max<long>(1, frames));
  std::printf("fixations on sites and points beyond eyes and head from the body when the saccade began: %ld, "
              "reached by turning trunk or feet: %ld\n",
              behind, turned);
  EXPECT_GT(frames, 50000);
  EXPECT_LE(share, 0.01);
  EXPECT_LE(static_cast<double>(at_limit) / frames, 0.02);
  EXPECT_EQ(turned, behind);
}

TEST(FidelityGaze, PursuitStaysWithinItsSpeedLimit) {
  // Inside a logged fixation on a moving figure the eyes move, relative to the world point
  // they were on (or, for a target carried with the body, to their own last direction), at
  // most pursuit_max_speed_deg_s (30 deg/s, Bahill 1983) + 10 %; faster targets are caught
  // up by logged saccades.
  double worst = 0.0;
  long pursuit_frames = 0, catch_ups = 0;
  std::vector<double> speeds;
  for (const Scenario& sc : scenarios()) {
    const int n = static_cast<int>(sc.agents.size());
    const double dt = sc.dt();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const GazeRun r = run(sc, seed);
      for (std::size_t i = 0; i < r.fixations.size(); ++i) {
        const FixationRecord& f = r.fixations[i];
        if (f.entry.kind != TargetKind::Figure || !r.ever_moved[f.entry.index]) continue;
        const std::int64_t last = std::min<std::int64_t>(f.end_frame, static_cast<std::int64_t>(r.centres.size()));
        for (std::int64_t k = f.start_frame + 1; k < last; ++k) {
          const Sample& a = r.at(k - 1, f.agent, n);
          const Sample& b = r.at(k, f.agent, n);
          // Relative to the world point the gaze was on (VOR and vergence hold it for free),
          // or for a target carried with the body, to the direction carried with the eye.
          const Vec3 aim = a.eye + a.gaze * (r.centres[k - 1][f.entry.index] - a.eye).norm();
          const double v = std::min(angle_between_deg(b.gaze, aim - b.eye), angle_between_deg(b.gaze, a.gaze)) / dt;
          worst = std::max(worst, v);
          speeds.push_back(v);
          ++pursuit_frames;
        }
        // A catch-up: the next fixation is on the same target, after a saccade.
        for (std::size_t j = i + 1; j < r.fixations.size(); ++j) {
          if (r.fixations[j].agent != f.agent) continue;
          catch_ups += r.fixations[j].entry.same_target(f.entry) && r.fixations[j].saccade_start_s >= f.end_s - 1e-9 &&
                       r.fixations[j].saccade_start_s < r.fixations[j].start_s;
          break;
        }
      }
    }
  }
  std::sort(speeds.begin(), speeds.end());
  const double p99 = speeds.empty() ? 0.0 : speeds[static_cast<std::size_t>(0.99 * (speeds.size() - 1))];
  const double limit = ModelParameters{}.pursuit_max_speed_deg_s;
  std::printf("pursuit: %ld frames, gaze speed on the target worst %.1f deg/s, 99th percentile %.1f (bound %.0f + 10 %%); %ld catch-up saccades\n",
              pursuit_frames, worst, p99, limit, catch_ups);
  EXPECT_GT(pursuit_frames, 1000);
  EXPECT_GT(catch_ups, 50);
  EXPECT_LE(worst, 1.1 * limit);
}

TEST(FidelityGaze, NoGlanceAfterItsRequestsDurationEndedBeyondTheNonLabileTail) {
  // A monitor's saccade still labile when its duration condition stops holding is
  // cancelled; only the last non_labile_s (80 ms, Fischer and Ramsperger 1984) goes.
  long glances = 0, after = 0;
  double worst_after_s = -1e9;
  const double tail = ModelParameters{}.non_labile_s;
  for (const Scenario& sc : scenarios()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const GazeRun r = run(sc, seed);
      // When each net with a duration condition ended (first frame it is Done).
      std::map<int, double> ended_s;
      for (std::size_t k = 1; k < r.nets.size(); ++k)
        for (std::size_t ni = 0; ni < r.nets[k].size(); ++ni)
          if (r.nets[k][ni] == NetPhase::Done && r.nets[k - 1][ni] == NetPhase::Active && !ended_s.count(static_cast<int>(ni)))
            ended_s[static_cast<int>(ni)] = static_cast<double>(k) * sc.dt();
      for (const FixationRecord& f : r.fixations) {
        if (f.entry.source != Source::MonitorNet || f.saccade_start_s < 0) continue;
        const auto it = ended_s.find(f.entry.net);
        if (it == ended_s.end()) continue;
        ++glances;
        const double late = f.saccade_start_s - it->second;
        worst_after_s = std::max(worst_after_s, late);
        after += late > tail + 1e-9;
      }
    }
  }
  std::printf("monitor glances of requests whose duration ended: %ld; saccade start after the end at most %.3f s "
              "(bound: the %.3f s non-labile tail); beyond it: %ld\n",
              glances, worst_after_s, tail, after);
  EXPECT_GT(glances, 100);
  EXPECT_EQ(after, 0);
}

TEST(FidelityGaze, SmallShiftsLeaveTheHeadStill) {
  // Seed App. A: a shift below 20 deg horizontal and 10 deg vertical moves the eyes only;
  // the head then stays still through the fixation while the body and target are still.
  long small = 0, head_moved = 0;
  for (const Scenario& sc : scenarios()) {
    const int n = static_cast<int>(sc.agents.size());
    const ModelParameters& p = sc.settings.model;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const GazeRun r = run(sc, seed);
      for (const FixationRecord& f : r.fixations) {
        if (f.saccade_start_s < 0 || !static_target(sc, r, f) || f.end_frame - f.start_frame < 2) continue;
        const std::int64_t k0 = static_cast<std::int64_t>(std::floor(f.saccade_start_s * sc.settings.frame_rate_hz + 1e-9));
        const std::int64_t last = std::min<std::int64_t>(f.end_frame, static_cast<std::int64_t>(r.centres.size())) - 1;
        if (k0 < 0 || last <= f.start_frame) continue;
        const Sample& before = r.at(k0, f.agent, n);
        const Sample& begin = r.at(f.start_frame, f.agent, n);
        const Sample& end = r.at(last, f.agent, n);
        const double eye_pan = 0.5 * (begin.he.eye[0].pan_deg + begin.he.eye[1].pan_deg) -
                               0.5 * (before.he.eye[0].pan_deg + before.he.eye[1].pan_deg);
        const double eye_tilt = 0.5 * (begin.he.eye[0].tilt_deg + begin.he.eye[1].tilt_deg) -
                                0.5 * (before.he.eye[0].tilt_deg + before.he.eye[1].tilt_deg);
        const bool head_in_shift = std::abs(begin.he.head.pan_deg - before.he.head.pan_deg) > 1e-6 ||
                                   std::abs(begin.he.head.tilt_deg - before.he.head.tilt_deg) > 1e-6;
        if (head_in_shift || std::abs(eye_pan) > p.head_threshold_h_deg || std::abs(eye_tilt) > p.head_threshold_v_deg)
          continue;
        if ((end.feet - before.feet).norm() > 1e-9 || end.body_heading_deg != before.body_heading_deg) continue;
        ++small;
        head_moved += std::abs(end.he.head.pan_deg - begin.he.head.pan_deg) > 0.05 ||
                      std::abs(end.he.head.tilt_deg - begin.he.head.tilt_deg) > 0.05;
      }
    }
  }
  std::printf("small shifts (< 20/10 deg) onto still targets by a still body: %ld; the head moved after %ld (%.2f %%, bound 0)\n",
              small, head_moved, 100.0 * head_moved / std::max<long>(1, small));
  EXPECT_GT(small, 150);
  EXPECT_EQ(head_moved, 0);
}

TEST(FidelityGaze, MotionIsNoticedOnlyAfterTheObjectIsInViewForAWhile) {
  // A ball emerges from behind a wall: the motion sensor lists it no earlier than 0.15 s
  // after its first visible frame (seed 4.2.3, Yarbus 1967); hidden again, it is dropped
  // from PList within plist_hidden_drop_s (0.25 s, Sperling 1960) plus a frame.
  const std::string yaml =
      "ava: 1\nsettings: {frame_rate: 30, duration: 6}\nworld:\n  figures:\n"
      "    - {name: floor, shape: plane, size: [60, 60], position: [0, 0, 0], color: [0.5, 0.5, 0.5]}\n"
      "    - {name: wall, shape: box, size: [4, 0.3, 3], position: [3, 6, 0], color: [0.7, 0.7, 0.7]}\n"
      "    - {name: wall2, shape: box, size: [4, 0.3, 3], position: [12, 6, 0], color: [0.7, 0.7, 0.7]}\n"
      "    - {name: ball, shape: sphere, radius: 0.15, color: [0.9, 0.1, 0.1], motion: {path: [[3, 8, 1.5], "
      "[20, 8, 1.5]], speed: 2.5, start: 0.5}}\n"
      "agents:\n  - {name: al, position: [0, 0], heading: 0, seed: 3, distractibility: 0.3}\n"
      "requests:\n  - {action: monitor, object: wall, threshold: 15}\n";
  const Scenario sc = load_scenario_text(yaml, "occlusion.yaml");
  const int ball = *sc.find_figure("ball");
  long runs_seen = 0, noticed = 0, dropped_late = 0;
  double earliest = 1e9;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SimState st = make_state(sc, seed);
    FrameLog log = make_frame_log(sc, st);
    std::int64_t first_visible = -1, posted = -1, hidden_since = -1;
    while (!st.finished) {
      step(sc, st, log);
      const AgentState& a = st.agents[0];
      const AgentFrame& f = log.agents[0];
      const Vec3 rel = st.figures[ball].centre - f.eye;
      const PanTilt g = pan_tilt_of(f.gaze), t = pan_tilt_of(rel);
      const bool in_field = std::abs(wrap_deg(t.pan_deg - g.pan_deg)) <= sc.agents[0].fov.peripheral_h_deg / 2 &&
                            std::abs(t.tilt_deg - g.tilt_deg) <= sc.agents[0].fov.peripheral_v_deg / 2;
      const int hit = first_hit(sc, st, f.eye, rel.normalized(), rel.norm(), sc.agents[0].figure);
      const bool visible = in_field && (hit == -1 || hit == ball) && st.figures[ball].moving;
      if (visible && first_visible < 0) first_visible = log.frame;
      if (!visible) first_visible = -1;  // a new episode starts at the next visible frame
      // PList as the logs show it: the entry being attended stays at its head.
      bool listed = false;
      for (int i = 0; i < f.plist_count; ++i) {
        const GazeEntry& e = log.entries[f.list_begin + f.intention_count + i];
        listed |= e.kind == TargetKind::Figure && e.index == ball;
      }
      (void)a;
      if (listed && posted < 0) {
        posted = log.frame;
        ASSERT_GE(first_visible, 0) << "seed " << seed << ": listed while not visible, frame " << log.frame;
        const double in_view_s = (posted - first_visible) * sc.dt();
        earliest = std::min(earliest, in_view_s);
        EXPECT_GE(in_view_s, sc.settings.model.motion_min_visible_s - 1e-9) << "seed " << seed;
        ++noticed;
      }
      if (hit != -1 && hit != ball) {
        if (hidden_since < 0) hidden_since = log.frame;
        if (listed && (log.frame - hidden_since) * sc.dt() > sc.settings.model.plist_hidden_drop_s + sc.dt() + 1e-9)
          ++dropped_late;
      } else {
        hidden_since = -1;
      }
      if (!listed) posted = -1;
    }
    ++runs_seen;
  }
  std::printf("ball emerging from occlusion: noticed %ld times in %ld runs, earliest %.3f s in view (bound %.2f s); "
              "kept on PList while hidden too long: %ld frames (bound 0)\n",
              noticed, runs_seen, earliest, sc.settings.model.motion_min_visible_s, dropped_late);
  EXPECT_GT(noticed, kSeeds / 2);
  EXPECT_EQ(dropped_late, 0);
}
