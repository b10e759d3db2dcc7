// Test helpers: load a scenario from text, run it, and keep what the logs say
// in a form tests can query (fixations, and per frame the lists as names).
#pragma once
#include <string>
#include <vector>

#include "sim/loader.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"

namespace ava::testing {

struct Fix {
  int agent;
  std::int64_t start, end;
  std::string target, kind, level, source;
  Vec3 point;
  double head_pan, head_tilt;
  double start_s, end_s;      ///< event times
  double saccade_start_s;     ///< when the saccade that brought the eyes began (-1: the initial line of sight)
  double landing_s;           ///< when that saccade ended
  bool refixation;            ///< a refixation within the object (GazeNet's timer fired, nothing new due)
};

struct FrameView {
  std::int64_t frame;
  int agent;
  std::vector<std::string> intention, plist;
  bool spontaneous;
  std::string target, level;
  Vec3 feet;
  HeadEyeState he;
  double inflation_s;
  int active_nets;
  Vec3 eye, gaze;             ///< the line of sight (frames.csv's eye_*, gaze_*)
  double body_heading_deg;
  GazePhase phase;
};

struct RunResult {
  std::vector<Fix> fixations;
  std::vector<FrameView> frames;  ///< every frame, every agent
  SimState final_state;
  const FrameView& at(std::int64_t frame, int agent = 0) const {
    for (const auto& f : frames)
      if (f.frame == frame && f.agent == agent) return f;
    throw std::out_of_range("no frame " + std::to_string(frame));
  }
  std::vector<Fix> of(int agent) const {
    std::vector<Fix> out;
    for (const auto& f : fixations)
      if (f.agent == agent) out.push_back(f);
    return out;
  }
};

inline Scenario load(const std::string& yaml) { return load_scenario_text(yaml, "test.yaml"); }

inline RunResult run(const Scenario& sc, std::uint64_t seed) {
  RunResult r;
  auto on_frame = [&](const SimState&, const FrameLog& log) {
    for (const FixationRecord& x : log.fixations) {
      r.fixations.push_back({x.agent, x.start_frame, x.end_frame, target_name(sc, x.entry, x.landed, x.point),
                             to_string(x.entry.kind), to_string(x.entry.level), to_string(x.entry.source), x.point,
                             x.he.head.pan_deg, x.he.head.tilt_deg, x.start_s, x.end_s, x.saccade_start_s,
                             x.landing_s, x.entry.refixation});
    }
    for (std::size_t i = 0; i < log.agents.size(); ++i) {
      const AgentFrame& f = log.agents[i];
      FrameView v{log.frame, static_cast<int>(i), {}, {}, f.spontaneous, "", "", f.feet, f.he, f.inflation_s,
                  f.active_nets, f.eye, f.gaze, f.body_heading_deg, f.phase};
      for (int k = 0; k < f.intention_count; ++k) v.intention.push_back(entry_name(sc, log.entries[f.list_begin + k]));
      for (int k = 0; k < f.plist_count; ++k)
        v.plist.push_back(entry_name(sc, log.entries[f.list_begin + f.intention_count + k]));
      if (f.has_target) {
        v.target = target_name(sc, f.target, f.landed, f.target.point);
        v.level = to_string(f.target.level);
      }
      r.frames.push_back(std::move(v));
    }
  };
  r.final_state = run_scenario(sc, seed, nullptr, on_frame);
  std::stable_sort(r.fixations.begin(), r.fixations.end(), [](const Fix& a, const Fix& b) {
    return a.agent != b.agent ? a.agent < b.agent : a.start < b.start;
  });
  return r;
}

inline bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// A flat world with a floor, a few figures, one agent: the base of many tests.
inline std::string base_world(const std::string& extra_figures, const std::string& agent_extra = "",
                              const std::string& settings_extra = "") {
  const std::string duration = settings_extra.find("duration:") == std::string::npos ? "  duration: 10\n" : "";
  return "ava: 1\nsettings:\n  frame_rate: 30\n" + duration + settings_extra +
         "world:\n  figures:\n"
         "    - {name: floor, shape: plane, size: [100, 100], position: [0, 0, 0], color: [0.5, 0.5, 0.5]}\n"
         "    - name: lamp\n      shape: box\n      size: [0.3, 0.3, 2]\n      position: [2, 8, 0]\n"
         "      color: [0.2, 0.2, 0.2]\n      sites: {bulb: [0, 0, 1.8]}\n"
         "      states: {schedule: [[0, green], [5, yellow]]}\n"
         // Scenery, so that spontaneous looking has somewhere to go.
         "    - {name: red_box, shape: box, size: [1, 1, 1], position: [-6, 6, 0], color: [0.9, 0.1, 0.1]}\n"
         "    - {name: blue_box, shape: box, size: [1, 1, 1], position: [6, 4, 0], color: [0.1, 0.2, 0.9]}\n"
         "    - {name: green_ball, shape: sphere, radius: 0.5, position: [-3, 12, 0.5], color: [0.1, 0.8, 0.2]}\n"
         "    - {name: white_post, shape: cylinder, radius: 0.2, height: 2, position: [5, 12, 0], "
         "color: [0.95, 0.95, 0.95]}\n" +
         extra_figures + "agents:\n  - {name: al, position: [0, 0], heading: 0, seed: 1" + agent_extra + "}\n";
}

}  // namespace ava::testing
