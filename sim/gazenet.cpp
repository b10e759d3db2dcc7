#include "sim/gazenet.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "sim/conspicuity.hpp"
#include "sim/headeye.hpp"
#include "sim/nets.hpp"
#include "sim/step.hpp"
#include "sim/world.hpp"

namespace ava {
namespace {

constexpr double kOnTargetDeg = 0.5;  ///< deg; eyes this close to the target have landed (as advance_shift)

bool in_field(const AgentSpec& spec, const Vec3& gaze, const Vec3& rel) {
  const PanTilt g = pan_tilt_of(gaze), t = pan_tilt_of(rel);
  return std::abs(wrap_deg(t.pan_deg - g.pan_deg)) <= spec.fov.peripheral_h_deg / 2 &&
         std::abs(t.tilt_deg - g.tilt_deg) <= spec.fov.peripheral_v_deg / 2;
}

/// Pursuit in progress: an exogenous figure still moving in view.
bool tracking(const Scenario& sc, const SimState& st, int agent) {
  const AgentState& a = st.agents[agent];
  if (a.phase != GazePhase::Fixating || !a.has_current || a.current.level != Level::Exogenous ||
      a.current.kind != TargetKind::Figure)
    return false;
  if (!st.figures[a.current.index].moving) return false;
  const Vec3 eye = cyclopean_eye(a.body, a.he);
  return in_field(sc.agents[agent], cyclopean_gaze(a.body, a.he), figure_centre(sc, st, a.current.index) - eye);
}

/// How long the current fixation holds before GazeNet may redirect the gaze.
double hold_time(const Scenario& sc, const AgentState& a) {
  const ModelParameters& p = sc.settings.model;
  switch (a.current.level) {
    case Level::Intentional: return p.min_fixation_s;
    case Level::Exogenous: return a.current.kind == TargetKind::Figure ? p.min_pursuit_s : p.min_fixation_s;
    case Level::Spontaneous:
      // Spontaneous looking "can be interrupted by any other type of behavior" (seed 4.2).
      return (a.intention.empty() && a.plist.empty()) ? p.spontaneous_dwell_s : p.min_fixation_s;
  }
  return p.min_fixation_s;
}

bool inhibited(const Scenario& sc, const SimState& st, const AgentState& a, const Vec3& eye, const Vec3& point) {
  const double window = sc.settings.model.inhibition_of_return_s;
  const double radius = 2.0 * sc.settings.model.foveal_refresh_deg;
  for (std::size_t i = 0; i < a.recent_points.size(); ++i) {
    if (st.time_s - a.recent_times[i] >= window) continue;
    if (angle_between_deg(a.recent_points[i] - eye, point - eye) < radius) return true;
  }
  return false;
}

/// The cached snapshot holds while nothing moved and the eyes did not.
bool snapshot_current(const SimState& st, const AgentState& a, const Vec3& eye, const Vec3& gaze) {
  return a.candidates_valid && st.moving.empty() && (eye - a.snapshot_eye).squaredNorm() < 1e-4 &&
         gaze.dot(a.snapshot_gaze) > std::cos(0.5 * kRadPerDeg);
}

/// Spontaneous looking (seed 4.2.5): the most conspicuous location in view not
/// under inhibition of return, so that locations are visited in succession;
/// false when there is none ("looks nowhere new").
bool next_spontaneous(const Scenario& sc, SimState& st, int agent, GazeEntry& out) {
  AgentState& a = st.agents[agent];
  const AgentSpec& spec = sc.agents[agent];
  const Vec3 eye = cyclopean_eye(a.body, a.he);
  const Vec3 gaze = cyclopean_gaze(a.body, a.he);
  if (!snapshot_current(st, a, eye, gaze)) {
    ViewRequest view;
    view.agent = agent;
    view.eye = eye;
    view.gaze = gaze;
    view.h_fov_deg = spec.fov.peripheral_h_deg;
    view.v_fov_deg = spec.fov.peripheral_v_deg;
    a.candidate_count = st.fov->conspicuous(sc, st, view, std::span<CandidatePoint>(a.candidates));
    a.candidates_valid = true;
    a.snapshot_eye = eye;
    a.snapshot_gaze = gaze;
  }
  for (int i = 0; i < a.candidate_count; ++i) {
    const CandidatePoint& c = a.candidates[i];
    if (inhibited(sc, st, a, eye, c.point)) continue;
    out = GazeEntry{};
    out.level = Level::Spontaneous;
    out.source = Source::SpontaneousNet;
    out.net = -1;
    if (c.figure >= 0 && c.whole_figure) {
      out.kind = TargetKind::Figure;
      out.index = c.figure;
    } else {
      out.kind = TargetKind::Point;
      out.point = c.point;
      out.index = c.figure;
    }
    a.nothing_visible = false;
    return true;
  }
  // Nothing in view, or everything in view looked at within the inhibition window.
  a.nothing_visible = true;
  return false;
}

enum class Choice { Stay, Shift };

/// Seed Fig. 4.3, one decision.
Choice decide(const Scenario& sc, SimState& st, int agent, GazeEntry& out, bool& from_list) {
  AgentState& a = st.agents[agent];
  const bool pursuing = tracking(sc, st, agent);
  const bool plist_busy = !a.plist.empty() || pursuing;
  from_list = true;
  if (!a.intention.empty()) {
    GazeEntry obj = a.intention.remove_head();
    if (plist_busy && a.rng.bernoulli(sc.agents[agent].distractibility)) {
      // Distracted: the PList head wins; the intention is dropped and its net
      // posts it again while its need lasts.
      if (!a.plist.empty()) {
        out = a.plist.remove_head();
        return Choice::Shift;
      }
      return Choice::Stay;  // keep tracking
    }
    out = obj;
    return Choice::Shift;
  }
  if (!a.plist.empty()) {
    out = a.plist.remove_head();
    return Choice::Shift;
  }
  if (pursuing) return Choice::Stay;
  from_list = false;
  a.spontaneous_active = true;
  if (!next_spontaneous(sc, st, agent, out)) return Choice::Stay;
  return Choice::Shift;
}

void begin_programming(const Scenario& sc, SimState& st, int agent, const GazeEntry& e, bool from_list) {
  AgentState& a = st.agents[agent];
  const ModelParameters& p = sc.settings.model;
  double inflation = 0.0;
  const double mean = mean_latency_s(sc, st, agent, e, &inflation);
  double lat = mean;
  if (p.latency_cv > 0.0) {
    // LATER (Carpenter and Williams 1995): the rate 1/latency is normal.
    const double r = (1.0 / mean) * (1.0 + p.latency_cv * a.rng.normal());
    lat = r > 0.0 ? 1.0 / r : 3.0 * mean;
  }
  a.latency_s = std::clamp(lat, p.min_latency_s, 3.0 * mean);
  a.inflation_s = inflation;
  a.pending = e;
  a.pending_from_list = from_list;
  a.phase = GazePhase::Programming;
  a.phase_t = 0.0;
}

void end_fixation(const Scenario& sc, SimState& st, int agent, FrameLog& log) {
  AgentState& a = st.agents[agent];
  if (!a.in_fixation) return;
  FixationRecord r;
  r.agent = agent;
  r.entry = a.fixation_entry;
  r.landed = a.fixation_landed;
  r.start_frame = a.fixation_start_frame;
  r.end_frame = st.frame;
  r.start_s = a.fixation_start_s;
  r.end_s = st.time_s;
  r.point = a.fixation_point;
  r.he = a.fixation_he;
  log.fixations.push_back(r);
  a.in_fixation = false;
  nets_on_fixation_end(sc, st, agent, cyclopean_eye(a.body, a.he), entry_point(sc, st, a.fixation_entry), st.time_s);
}

void land(const Scenario& sc, SimState& st, int agent) {
  AgentState& a = st.agents[agent];
  a.phase = GazePhase::Fixating;
  a.phase_t = 0.0;
  a.in_fixation = true;
  a.fixation_entry = a.current;
  a.fixation_start_frame = st.frame;
  a.fixation_start_s = st.time_s;
  a.fixation_point = entry_point(sc, st, a.current);
  a.fixation_he = a.he;
  a.fixation_landed = entry_figure(sc, a.current);
  // A point whose figure is known (the snapshot's id buffer, a search ray)
  // keeps it; others are found by casting the line of sight.
  if (a.current.kind == TargetKind::Point && a.current.index < 0) {
    const Vec3 eye = cyclopean_eye(a.body, a.he);
    const Vec3 d = a.fixation_point - eye;
    const double n = d.norm();
    if (n > 1e-9) a.fixation_landed = first_hit(sc, st, eye, d / n, n * 1.001 + 0.01, sc.agents[agent].figure);
  }
  // Inhibition of return remembers where the eyes went.
  if (!a.recent_points.empty()) {
    a.recent_points[a.recent_next] = a.fixation_point;
    a.recent_times[a.recent_next] = st.time_s;
    a.recent_next = (a.recent_next + 1) % static_cast<int>(a.recent_points.size());
  }
  nets_on_fixation_start(sc, st, agent, a.current);
}

void start_saccade(const Scenario& sc, SimState& st, int agent, FrameLog& log) {
  AgentState& a = st.agents[agent];
  end_fixation(sc, st, agent, log);
  a.current = a.pending;
  a.current_from_list = a.pending_from_list;
  a.has_current = true;
  a.plan = plan_shift(a.body, a.he, entry_point(sc, st, a.current), sc.agents[agent].limits, sc.settings.model);
  a.phase = GazePhase::Saccade;
  a.phase_t = 0.0;
  a.shift_t = 0.0;
  a.head_following = false;
}

/// The entry being looked at has had its glance: it leaves its list and the
/// nets' memory of what is in the fovea refreshes, though the eyes stay.
void serve_current(const Scenario& sc, SimState& st, int agent) {
  AgentState& a = st.agents[agent];
  if (!a.current_from_list || a.phase != GazePhase::Fixating) return;
  a.current_from_list = false;
  nets_on_fixation_end(sc, st, agent, cyclopean_eye(a.body, a.he), entry_point(sc, st, a.current), st.time_s);
}

void try_decide(const Scenario& sc, SimState& st, int agent) {
  AgentState& a = st.agents[agent];
  GazeEntry e;
  bool from_list = false;
  a.spontaneous_active = false;
  const Choice c = decide(sc, st, agent, e, from_list);
  if (c == Choice::Shift) {
    if (a.has_current && a.phase == GazePhase::Fixating && a.current.same_target(e)) {
      // Already looking there: the entry is served by the fixation in progress.
      if (from_list) a.current_from_list = true;
      a.phase_t = 0.0;
      return;
    }
    if (!a.spontaneous_active) a.candidates_valid = false;  // a task or capture ends the episode
    begin_programming(sc, st, agent, e, from_list);
  } else {
    // Nothing new to look at: a task glance is done though the eyes stay.
    // A pursuit kept on by distraction stays on PList while it lasts.
    if (!tracking(sc, st, agent)) serve_current(sc, st, agent);
    a.phase_t = 0.0;  // hold for another period before re-deciding
  }
}

}  // namespace

double mean_latency_s(const Scenario& sc, const SimState& st, int agent, const GazeEntry& target,
                      double* inflation) {
  const ModelParameters& p = sc.settings.model;
  const AgentState& a = st.agents[agent];
  // Express saccades only when attention is not engaged by a task (seed ch. 3).
  const bool engaged = target.level == Level::Intentional || attention_engaged(st, agent);
  const double base = engaged ? p.engaged_latency_s : p.express_latency_s;
  const double competing = static_cast<double>(a.intention.size() + a.plist.size());  // besides the target
  double extra = p.latency_per_competing_item_s * competing;
  if (target.level == Level::Intentional && divided_attention(st, agent))
    extra += p.divided_attention_plist_s * static_cast<double>(a.plist.size());
  if (inflation) *inflation = extra;
  return base + extra;
}

void gaze_net(const Scenario& sc, SimState& st, int agent, FrameLog& log) {
  AgentState& a = st.agents[agent];
  const AgentSpec& spec = sc.agents[agent];
  const ModelParameters& p = sc.settings.model;
  const double dt = sc.dt();
  switch (a.phase) {
    case GazePhase::Start:
      try_decide(sc, st, agent);
      break;
    case GazePhase::Fixating:
      if (a.phase_t + 1e-9 >= hold_time(sc, a)) try_decide(sc, st, agent);
      break;
    case GazePhase::Programming:
      // Spontaneous looking yields to any list entry while the saccade is still labile.
      if (a.pending.level == Level::Spontaneous && (!a.intention.empty() || !a.plist.empty()) &&
          a.latency_s - a.phase_t > p.non_labile_s) {
        a.phase = a.has_current ? GazePhase::Fixating : GazePhase::Start;
        a.candidates_valid = false;
        try_decide(sc, st, agent);
      } else if (a.phase_t + 1e-9 >= a.latency_s) {
        start_saccade(sc, st, agent, log);
      }
      break;
    case GazePhase::Saccade:
      break;
  }
  // Head and eyes.
  switch (a.phase) {
    case GazePhase::Start:
      break;
    case GazePhase::Fixating:
    case GazePhase::Programming:
      if (!a.has_current) break;
      if (a.head_following) {
        // The eyes are on the target; the head completes the shift, eyes counter-rotating (VOR).
        a.shift_t += dt;
        advance_shift(a.he, a.body, entry_point(sc, st, a.current), a.plan, a.shift_t, spec.limits, p);
        a.head_following = a.shift_t + 1e-9 < a.plan.head_s;
      } else {
        hold_gaze(a.he, a.body, entry_point(sc, st, a.current), dt, spec.limits, p);
      }
      break;
    case GazePhase::Saccade: {
      a.shift_t += dt;
      const Vec3 target = entry_point(sc, st, a.current);
      const bool done = advance_shift(a.he, a.body, target, a.plan, a.shift_t, spec.limits, p);
      // The fixation begins when the eyes land, not when the head arrives
      // (or, for a target beyond reach, when the shift is over).
      const bool on = gaze_error_deg(a.body, a.he, target) <= kOnTargetDeg;
      if (done || (a.shift_t + 1e-9 >= a.plan.saccade_s && on)) {
        a.head_following = !done && a.shift_t + 1e-9 < a.plan.head_s;
        land(sc, st, agent);
      }
      break;
    }
  }
  a.phase_t += dt;
}

void close_fixation(const Scenario& sc, SimState& st, int agent, FrameLog& log) {
  end_fixation(sc, st, agent, log);
}

}  // namespace ava
