// Head-eye coordination: seed Appendix A (Fig. A.1, after Zhao and Achorn 1994 and
// Sparks 1989) made continuous in time. See sim/headeye.hpp for the frames.
#include "sim/headeye.hpp"

#include <algorithm>
#include <cmath>

namespace ava {
namespace {

using Mat3 = Eigen::Matrix3d;

// Pan about z, then tilt about the rotated x (right) axis: maps +y (forward) to
// direction_from({pan, tilt}), so pan_tilt_of inverts it (Fick gimbal).
Mat3 rot(double pan_deg, double tilt_deg) {
  return (Eigen::AngleAxisd(rad(pan_deg), Vec3::UnitZ()) *
          Eigen::AngleAxisd(rad(tilt_deg), Vec3::UnitX()))
      .toRotationMatrix();
}

Mat3 head_rot(const BodyPose& b, const HeadEyeState& s) {
  return rot(b.heading_deg + s.head.pan_deg, s.head.tilt_deg);
}

Vec3 unit(const Vec3& v) {
  const double n = v.norm();
  return n > 0.0 ? Vec3(v / n) : Vec3::UnitY();
}

double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// Rotates unit `a` toward unit `b` by `angle_deg` (not past b), on the great circle.
Vec3 rotate_toward(const Vec3& a, const Vec3& b, double angle_deg) {
  const double full = angle_between_deg(a, b);
  if (full <= 0.0) return b;
  if (angle_deg >= full) return b;
  Vec3 axis = a.cross(b);
  if (axis.norm() < 1e-12) {  // opposite directions: turn about the vertical (leftward)
    axis = Vec3::UnitZ() - a.z() * a;
    if (axis.norm() < 1e-12) axis = Vec3::UnitX();
  }
  return Eigen::AngleAxisd(rad(angle_deg), axis.normalized()) * a;
}

Vec3 slerp(const Vec3& a, const Vec3& b, double f) {
  return rotate_toward(a, b, f * angle_between_deg(a, b));
}

PanTilt clamp_pt(PanTilt a, double pan_lim, double tilt_lim) {
  return {std::clamp(a.pan_deg, -pan_lim, pan_lim), std::clamp(a.tilt_deg, -tilt_lim, tilt_lim)};
}

bool beyond(PanTilt a, double pan_lim, double tilt_lim) {
  constexpr double kEps = 1e-9;
  return std::abs(a.pan_deg) > pan_lim + kEps || std::abs(a.tilt_deg) > tilt_lim + kEps;
}

// Eye-in-head angles that point eye `e` at world point `p` with the head as in `s`.
PanTilt eye_angles_to(const BodyPose& b, const HeadEyeState& s, Eye e, const Vec3& p) {
  return pan_tilt_of(head_rot(b, s).transpose() * (p - eye_centre(b, s, e)));
}

// Head-on-body angles whose forward axis, from the neck base, passes through `p` (beta + head).
PanTilt head_angles_to(const BodyPose& b, const Vec3& p) {
  return pan_tilt_of(rot(b.heading_deg, 0.0).transpose() * (p - neck_base(b)));
}

// Points both eyes at `p` (vergence), clamped; true if every eye reached it.
bool aim_eyes(HeadEyeState& s, const BodyPose& b, const Vec3& p, const JointLimits& lim) {
  bool reached = true;
  for (Eye e : {Eye::Left, Eye::Right}) {
    const PanTilt want = eye_angles_to(b, s, e, p);
    if (beyond(want, lim.eye_pan_deg, lim.eye_tilt_deg)) reached = false;
    s.eye[static_cast<int>(e)] = clamp_pt(want, lim.eye_pan_deg, lim.eye_tilt_deg);
  }
  return reached;
}

}  // namespace

Vec3 neck_base(const BodyPose& body) {
  return body.feet + Vec3(0.0, 0.0, body.eye_height_m - kNeckBelowEyes_m);
}

Vec3 eye_centre(const BodyPose& body, const HeadEyeState& s, Eye e) {
  // Facing +y, left is -x.
  const double side = (e == Eye::Left ? -0.5 : 0.5) * body.ipd_m;
  return neck_base(body) + head_rot(body, s) * Vec3(side, kEyesForward_m, kNeckBelowEyes_m);
}

Vec3 cyclopean_eye(const BodyPose& body, const HeadEyeState& s) {
  return 0.5 * (eye_centre(body, s, Eye::Left) + eye_centre(body, s, Eye::Right));
}

Vec3 gaze_direction(const BodyPose& body, const HeadEyeState& s, Eye e) {
  return head_rot(body, s) * direction_from(s.eye[static_cast<int>(e)]);
}

Vec3 cyclopean_gaze(const BodyPose& body, const HeadEyeState& s) {
  return unit(gaze_direction(body, s, Eye::Left) + gaze_direction(body, s, Eye::Right));
}

PanTilt head_world(const BodyPose& body, const HeadEyeState& s) {
  return {wrap_deg(body.heading_deg + s.head.pan_deg), s.head.tilt_deg};
}

Displacements appendix_a(const BodyPose& body, const HeadEyeState& s, const Vec3& target,
                         const ModelParameters& p) {
  Displacements d;
  for (int i = 0; i < 2; ++i) {
    // theta: required eye-in-head minus current, i.e. the displacement in the eye's own frame.
    const PanTilt want = eye_angles_to(body, s, static_cast<Eye>(i), target);
    d.eye[i] = {wrap_deg(want.pan_deg - s.eye[i].pan_deg), want.tilt_deg - s.eye[i].tilt_deg};
    if (std::abs(d.eye[i].tilt_deg) > p.head_threshold_v_deg ||
        std::abs(d.eye[i].pan_deg) > p.head_threshold_h_deg)
      d.combined = true;
  }
  // beta: computed independently of the eyes, from the neck base (Fig. A.1).
  const PanTilt h = head_angles_to(body, target);
  d.head = {wrap_deg(h.pan_deg - s.head.pan_deg), h.tilt_deg - s.head.tilt_deg};
  return d;
}

double saccade_duration_s(double amplitude_deg, const ModelParameters& p) {
  return (p.saccade_ms_per_deg * std::abs(amplitude_deg) + p.saccade_intercept_ms) / 1000.0;
}

ShiftPlan plan_shift(const BodyPose& body, const HeadEyeState& s, const Vec3& target,
                     const JointLimits& lim, const ModelParameters& p) {
  ShiftPlan plan;
  plan.start = s;
  plan.amplitude_deg =
      angle_between_deg(cyclopean_gaze(body, s), target - cyclopean_eye(body, s));
  plan.saccade_s = saccade_duration_s(plan.amplitude_deg, p);
  const Displacements d = appendix_a(body, s, target, p);
  plan.combined = d.combined;
  plan.head_goal = s.head;  // Fig. A.1 "else beta = 0": small shifts move the eyes only
  if (plan.combined) {
    plan.head_goal = clamp_pt({s.head.pan_deg + d.head.pan_deg, s.head.tilt_deg + d.head.tilt_deg},
                              lim.head_pan_deg, lim.head_tilt_deg);
    const double travel = std::hypot(plan.head_goal.pan_deg - s.head.pan_deg,
                                     plan.head_goal.tilt_deg - s.head.tilt_deg);
    // The head is slower than the eye and never finishes before the saccade (Freedman and Sparks 1997).
    const double t = p.head_speed_deg_s > 0.0 ? travel / p.head_speed_deg_s : 0.0;
    plan.head_s = std::max(t, plan.saccade_s);
  }
  return plan;
}

bool advance_shift(HeadEyeState& s, const BodyPose& body, const Vec3& target, const ShiftPlan& plan,
                   double t_s, const JointLimits& lim, const ModelParameters& p) {
  (void)p;  // durations were fixed by plan_shift
  // Head: its own minimum-jerk profile, independent of the eyes.
  const double uh = plan.head_s > 0.0 ? t_s / plan.head_s : 1.0;
  const double fh = plan.combined ? min_jerk(uh) : 0.0;
  s.head = clamp_pt({plan.start.head.pan_deg + fh * (plan.head_goal.pan_deg - plan.start.head.pan_deg),
                     plan.start.head.tilt_deg + fh * (plan.head_goal.tilt_deg - plan.start.head.tilt_deg)},
                    lim.head_pan_deg, lim.head_tilt_deg);

  if (t_s < plan.saccade_s) {
    // Saccade: world lines of sight sweep toward the target, VOR off in a combined shift
    // (Sparks 1989), eyes going only as far as their limits allow (App. A).
    const double fe = min_jerk(t_s / plan.saccade_s);
    for (Eye e : {Eye::Left, Eye::Right}) {
      const Vec3 from = gaze_direction(body, plan.start, e);
      const Vec3 to = unit(target - eye_centre(body, s, e));
      const Vec3 d = slerp(from, to, fe);
      s.eye[static_cast<int>(e)] =
          clamp_pt(pan_tilt_of(head_rot(body, s).transpose() * d), lim.eye_pan_deg, lim.eye_tilt_deg);
    }
    s.vor_on = !plan.combined;
    s.has_aim = false;
    return false;
  }
  // After the saccade: VOR on, eyes re-aimed every frame, which counter-rotates them
  // while the head still moves and realigns them "in the next frame" once it is aligned (App. A).
  // An eye not pinned is aimed exactly; a pinned one is as close as the limits allow.
  const bool reached = aim_eyes(s, body, target, lim);
  s.vor_on = true;
  s.has_aim = true;
  s.aim = target;
  const bool on = !reached || gaze_error_deg(body, s, target) <= 0.5;
  return on && t_s >= plan.head_s;
}

void hold_gaze(HeadEyeState& s, const BodyPose& body, const Vec3& target, double dt_s,
               const JointLimits& lim, const ModelParameters& p) {
  const Vec3 cyc = cyclopean_eye(body, s);
  const Vec3 to_target = target - cyc;
  const double dist = to_target.norm();
  // Where the eyes were aimed, seen from where the eyes are now: VOR and vergence keep
  // a world point fixated whatever the body and head did, so only target motion is left.
  const Vec3 before = s.has_aim ? Vec3(s.aim - cyc) : Vec3(cyclopean_gaze(body, s) * dist);
  const double err = angle_between_deg(before, to_target);
  const double step = p.pursuit_max_speed_deg_s * dt_s;
  Vec3 aim = target;
  if (err > step && err <= p.catch_up_threshold_deg) {
    // Pursuit falls behind a fast target (Bahill 1983); larger errors get a catch-up saccade.
    aim = cyc + rotate_toward(unit(before), unit(to_target), step) * dist;
  }

  // Appendix A every frame: an eye past the threshold brings the head along, at a finite speed.
  bool turn = false;
  for (Eye e : {Eye::Left, Eye::Right}) {
    const PanTilt want = eye_angles_to(body, s, e, aim);
    if (std::abs(want.pan_deg) > p.head_threshold_h_deg ||
        std::abs(want.tilt_deg) > p.head_threshold_v_deg)
      turn = true;
  }
  if (turn) {
    const PanTilt goal = clamp_pt(head_angles_to(body, target), lim.head_pan_deg, lim.head_tilt_deg);
    const double dp = wrap_deg(goal.pan_deg - s.head.pan_deg), dt = goal.tilt_deg - s.head.tilt_deg;
    const double len = std::hypot(dp, dt), max_step = p.head_speed_deg_s * dt_s;
    const double f = len > max_step ? max_step / len : 1.0;
    s.head = clamp_pt({s.head.pan_deg + f * dp, s.head.tilt_deg + f * dt}, lim.head_pan_deg,
                      lim.head_tilt_deg);
  }
  // Eyes counter-rotate for the head's move (VOR on, not speed limited).
  aim_eyes(s, body, aim, lim);
  s.vor_on = true;
  s.has_aim = true;
  s.aim = aim;
}

double gaze_error_deg(const BodyPose& body, const HeadEyeState& s, const Vec3& target) {
  double worst = 0.0;
  for (Eye e : {Eye::Left, Eye::Right})
    worst = std::max(worst, angle_between_deg(gaze_direction(body, s, e), target - eye_centre(body, s, e)));
  return worst;
}

void clamp_to_limits(HeadEyeState& s, const JointLimits& lim) {
  s.head = clamp_pt(s.head, lim.head_pan_deg, lim.head_tilt_deg);
  for (PanTilt& e : s.eye) e = clamp_pt(e, lim.eye_pan_deg, lim.eye_tilt_deg);
}

}  // namespace ava
