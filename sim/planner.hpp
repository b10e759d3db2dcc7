// Walk path planning on the ground plane: the straight line when it is clear,
// else the shortest path on the visibility graph of the obstacles' footprints
// inflated by the body radius. Only figures marked `obstacle` are planned
// around; avoid figures (toys) are handled while walking, once seen.
#pragma once
#include <optional>
#include <span>
#include <vector>

#include "sim/math.hpp"

namespace ava {

struct PlanQuery {
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();                ///< the point to walk to
  std::span<const std::vector<Vec2>> obstacles;  ///< convex footprints (sim/geometry.hpp)
  double clearance_m = 0.25;               ///< body radius: keep this far from every obstacle
  std::optional<std::pair<Vec2, Vec2>> bounds;  ///< walkable rectangle (min, max), if any
};

/// Waypoints from start (excluded) to goal (included), or nullopt when the goal
/// cannot be reached (inside an obstacle, outside the bounds, or walled off).
std::optional<std::vector<Vec2>> plan_path(const PlanQuery& q);

}  // namespace ava
