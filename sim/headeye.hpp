// Head-eye coordination, seed Appendix A (after Zhao and Achorn 1994, Sparks 1989),
// made continuous in time: the eye saccade follows the main sequence, the head
// moves at a finite speed, VOR is off during a large shift and on afterwards.
//
// Frames: the body stands at `BodyPose::feet` facing `heading_deg` (pan convention
// of sim/math.hpp). The head pans/tilts on the body about the neck base; each eye
// pans/tilts in the head. Joint angles are relative to the parent, degrees.
#pragma once
#include "sim/math.hpp"
#include "sim/parameters.hpp"
#include "sim/scenario.hpp"

namespace ava {

struct BodyPose {
  Vec3 feet = Vec3::Zero();   ///< m, on the ground
  double heading_deg = 0.0;   ///< body pan in the world
  double eye_height_m = 1.65; ///< m, eyes above the feet with the head level
  double ipd_m = 0.063;       ///< m
};

enum class Eye : int { Left = 0, Right = 1 };

struct HeadEyeState {
  PanTilt head;      ///< head on body, degrees
  PanTilt eye[2];    ///< each eye in the head, degrees: [Left], [Right]
  bool vor_on = true;///< off during the eye part of a combined shift (seed App. A)
  /// World point the eyes are aimed at (m), kept by advance_shift and hold_gaze so that
  /// hold_gaze can tell body/head motion (VOR, exact) from target motion (pursuit, speed
  /// limited). has_aim false = unknown (mid-saccade or joints set by hand): hold_gaze then
  /// takes the current line of sight. Reset it after setting joint angles directly.
  bool has_aim = false;
  Vec3 aim = Vec3::Zero();
};

/// Head geometry constants: neck base 0.10 m below and eyes 0.08 m in front of it.
inline constexpr double kNeckBelowEyes_m = 0.10;  ///< m; adult head (NASA-STD-3000 anthropometry, rounded)
inline constexpr double kEyesForward_m = 0.08;    ///< m; same source

Vec3 neck_base(const BodyPose& body);                               ///< world, m
Vec3 eye_centre(const BodyPose& body, const HeadEyeState& s, Eye e);  ///< world, m
Vec3 cyclopean_eye(const BodyPose& body, const HeadEyeState& s);      ///< midpoint of the eyes, world, m
Vec3 gaze_direction(const BodyPose& body, const HeadEyeState& s, Eye e);  ///< unit, world
Vec3 cyclopean_gaze(const BodyPose& body, const HeadEyeState& s);     ///< unit, mean of both eyes' lines of sight
/// Head direction in the world (pan/tilt relative to world north and horizon).
PanTilt head_world(const BodyPose& body, const HeadEyeState& s);

/// The displacements of seed Fig. A.1 for one frame: for each eye the pan/tilt
/// that aligns it with the target from where it points now (theta), and for the
/// head the pan/tilt that aligns the head (beta); `combined` when any eye needs
/// more than the horizontal or vertical threshold. beta is given even when not
/// combined; Fig. A.1's "else beta = 0" is applied by plan_shift and hold_gaze.
struct Displacements {
  PanTilt eye[2];
  PanTilt head;
  bool combined = false;
};
Displacements appendix_a(const BodyPose& body, const HeadEyeState& s, const Vec3& target,
                         const ModelParameters& p);

/// A gaze shift as planned when the saccade starts.
struct ShiftPlan {
  bool combined = false;      ///< head moves too (seed App. A thresholds)
  HeadEyeState start;         ///< joint angles at the start
  PanTilt head_goal;          ///< head on body at the end, within joint limits
  double amplitude_deg = 0.0; ///< angle between the line of sight now and the target
  double saccade_s = 0.0;     ///< eye saccade duration, main sequence: ms_per_deg * A + intercept
  double head_s = 0.0;        ///< head movement duration (0 when not combined)
};
ShiftPlan plan_shift(const BodyPose& body, const HeadEyeState& s, const Vec3& target,
                     const JointLimits& lim, const ModelParameters& p);

/// One frame of a shift in progress, `t_s` after it started (t_s > 0). During
/// the saccade the lines of sight move along a minimum-jerk profile toward the
/// target with VOR off, eyes clamped to their limits; the head follows its own
/// minimum-jerk profile to head_goal; after the saccade VOR is on and the eyes
/// realign on the target every frame (counter-rotating while the head moves).
/// Returns true once the eyes are on the target (within 0.5 deg or at a limit)
/// and the saccade and head times are over.
bool advance_shift(HeadEyeState& s, const BodyPose& body, const Vec3& target, const ShiftPlan& plan,
                   double t_s, const JointLimits& lim, const ModelParameters& p);

/// One frame of fixation or pursuit of `target` (which may move, and the body
/// may move): Appendix A run every frame. Eyes realign (VOR on); a pursuit
/// movement is limited to pursuit_max_speed_deg_s, with a catch-up jump when
/// the error exceeds catch_up_threshold_deg; when an eye would pass the
/// horizontal/vertical threshold the head turns toward the target at
/// head_speed_deg_s. All within joint limits.
void hold_gaze(HeadEyeState& s, const BodyPose& body, const Vec3& target, double dt_s,
               const JointLimits& lim, const ModelParameters& p);

/// Largest angle over both eyes between the line of sight and the direction from
/// that eye to `target`, degrees: 0 when both eyes fixate it.
double gaze_error_deg(const BodyPose& body, const HeadEyeState& s, const Vec3& target);

/// Clamp joint angles to the limits.
void clamp_to_limits(HeadEyeState& s, const JointLimits& lim);

/// Main-sequence duration of a saccade of `amplitude_deg`, seconds.
double saccade_duration_s(double amplitude_deg, const ModelParameters& p);

}  // namespace ava
