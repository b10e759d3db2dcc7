// Small geometry vocabulary shared by every sim/ module.
// World frame: x east, y north, z up, metres. Angles in the API are degrees
// unless a name ends in _rad.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace ava {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

inline double deg(double rad) { return rad * kDegPerRad; }
inline double rad(double deg) { return deg * kRadPerDeg; }

/// Wraps an angle to (-180, 180] degrees.
inline double wrap_deg(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a <= 0.0) a += 360.0;
  return a - 180.0;
}

/// Pan and tilt of a direction in some frame. Pan 0 looks along +y (north), positive pan turns left (counter-clockwise seen
/// from above), tilt positive looks up.
struct PanTilt {
  double pan_deg = 0.0;   ///< degrees, (-180, 180]
  double tilt_deg = 0.0;  ///< degrees, [-90, 90]
};

inline PanTilt pan_tilt_of(const Vec3& d) {
  const double h = std::hypot(d.x(), d.y());
  return {deg(std::atan2(-d.x(), d.y())), deg(std::atan2(d.z(), h))};
}

inline Vec3 direction_from(PanTilt a) {
  const double p = rad(a.pan_deg), t = rad(a.tilt_deg);
  return {-std::sin(p) * std::cos(t), std::cos(p) * std::cos(t), std::sin(t)};
}

/// Angle between two directions, degrees [0, 180]. Inputs need not be unit.
inline double angle_between_deg(const Vec3& a, const Vec3& b) {
  const double na = a.norm(), nb = b.norm();
  if (na <= 0.0 || nb <= 0.0) return 0.0;
  return deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

}  // namespace ava
