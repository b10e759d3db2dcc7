#include "sim/motor.hpp"

#include <algorithm>
#include <cmath>

#include "sim/geometry.hpp"
#include "sim/world.hpp"

namespace ava {

bool has_motor(Action a) {
  switch (a) {
    case Action::Walk:
    case Action::Reach:
    case Action::Grasp:
    case Action::Lift:
    case Action::PutDown:
    case Action::Pull:
    case Action::Push:
      return true;
    case Action::Monitor:
    case Action::LimitMonitor:
    case Action::Search:
      return false;
  }
  return false;
}

double fitts_time_s(double distance_m, double width_m, const ModelParameters& p) {
  const double ratio = 2.0 * distance_m / width_m;
  return ratio <= 1.0 ? p.fitts_a_s : p.fitts_a_s + p.fitts_b_s * std::log2(ratio);
}

namespace {

Vec3 body_point(const BodyPose& body, double right, double forward, double up) {
  const double h = rad(body.heading_deg);
  // Forward is direction_from({heading, 0}); right is forward turned -90 deg.
  const Vec3 fwd(-std::sin(h), std::cos(h), 0.0);
  const Vec3 rgt(std::cos(h), std::sin(h), 0.0);
  return body.feet + right * rgt + forward * fwd + Vec3(0, 0, up);
}

constexpr double kGraspClose_s = 0.3;  ///< s to close the hand on a grip; model's choice
constexpr double kLift_m = 0.3;        ///< m a lift raises the object; model's choice
constexpr double kPushPull_m = 0.3;    ///< m a push or pull moves it; model's choice
constexpr double kTurnRate_deg_s = 180.0;  ///< deg/s body turn while walking; model's choice

/// The point the hand goes to for a reach-type request: the mean of its sites
/// on the object, else the object's centre.
Vec3 object_grip(const Scenario& sc, const SimState& st, const Request& r) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int s : r.sites) {
    if (sc.sites[s].figure == r.object) {
      sum += st.site_world[s];
      ++n;
    }
  }
  return n > 0 ? Vec3(sum / n) : figure_centre(sc, st, r.object);
}

Vec3 goal_point(const Scenario& sc, const SimState& st, const TargetRef& g) {
  switch (g.kind) {
    case TargetRef::Kind::Site: return st.site_world[g.index];
    case TargetRef::Kind::Figure: {
      const PlacedShape s = placed_now(sc, st, g.index);
      return centre_of_mass(s) + Vec3(0, 0, 0.5 * (s.shape == Shape::Sphere ? 2 * s.size.x() : s.size.z()));
    }
    case TargetRef::Kind::Point: return g.point;
    case TargetRef::Kind::None: break;
  }
  return Vec3::Zero();
}

void begin_hand(AgentState& a, const Vec3& to, double width, const ModelParameters& p) {
  a.hand_from = a.hand;
  a.hand_to = to;
  a.hand_t = 0.0;
  a.hand_T = fitts_time_s((to - a.hand).norm(), width, p);
}

double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

/// Hand stages of each action: 0 = go to the object (and grasp), 1 = move it.
bool needs_approach(Action a) {
  return a == Action::Reach || a == Action::Grasp || a == Action::Lift || a == Action::Pull ||
         a == Action::Push || a == Action::PutDown;
}

}  // namespace

Vec3 hand_rest(const AgentSpec& spec, const BodyPose& body) {
  return body_point(body, 0.2, 0.1, spec.eye_height_m - 0.8);
}

Vec3 shoulder(const AgentSpec& spec, const BodyPose& body) {
  return body_point(body, 0.18, 0.0, spec.eye_height_m - 0.25);
}

namespace {

/// Would a walker standing at ground point p have arrived at the request's goal?
bool arrived_at(const Scenario& sc, const SimState& st, const Request& r, const Vec2& feet) {
  const double stop = sc.settings.model.stop_distance_m;
  switch (r.goal.kind) {
    case TargetRef::Kind::Figure:
      return ground_distance(placed_now(sc, st, r.goal.index), feet) <= stop;
    case TargetRef::Kind::Site: {
      const Vec3& w = st.site_world[r.goal.index];
      return std::hypot(w.x() - feet.x(), w.y() - feet.y()) <= stop;
    }
    case TargetRef::Kind::Point:
    case TargetRef::Kind::None:
      return std::hypot(r.goal.point.x() - feet.x(), r.goal.point.y() - feet.y()) <= stop;
  }
  return true;
}

/// Length of the walk from `from` along the path to where it will end, m.
double walk_length(const Scenario& sc, const SimState& st, const Request& r, Vec2 from) {
  constexpr double kStep = 0.01;  // m; resolution of the estimate
  double len = 0.0;
  for (const Vec2& w : r.path) {
    const double seg = (w - from).norm();
    const int n = static_cast<int>(std::ceil(seg / kStep));
    for (int i = 1; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      if (arrived_at(sc, st, r, from + u * (w - from))) return len + u * seg;
    }
    len += seg;
    from = w;
  }
  return len;
}

}  // namespace

bool walk_arrived(const Scenario& sc, const SimState& st, int agent, const Request& r) {
  const AgentState& a = st.agents[agent];
  return arrived_at(sc, st, r, Vec2(a.body.feet.x(), a.body.feet.y()));
}

void start_motor(const Scenario& sc, SimState& st, int agent, int request) {
  AgentState& a = st.agents[agent];
  const Request& r = sc.requests[request];
  const ModelParameters& p = sc.settings.model;
  a.motor_request = request;
  a.motor_progress = 0.0;
  a.hand_t = a.hand_T = 0.0;
  if (r.action == Action::Walk) {
    a.motor = MotorPhase::Walking;
    a.path_next = 0;
    a.walk_done_m = 0.0;
    // Progress (for the expectation flag) counts toward where the walk ends, not the goal's centre.
    a.walk_total_m = std::max(walk_length(sc, st, r, Vec2(a.body.feet.x(), a.body.feet.y())), 1e-6);
    return;
  }
  a.motor = MotorPhase::Hand;
  // Stage 0: the hand to the object unless it already holds it.
  const bool holding = r.object >= 0 && a.held == r.object;
  a.path_next = holding || !needs_approach(r.action) ? 1 : 0;
  if (a.path_next == 0) {
    begin_hand(a, object_grip(sc, st, r), p.grasp_width_m, p);
  } else {
    a.hand_T = 0.0;  // stage 1 begins in motor_step
  }
}

void motor_step(const Scenario& sc, SimState& st, int agent) {
  AgentState& a = st.agents[agent];
  const AgentSpec& spec = sc.agents[agent];
  const ModelParameters& p = sc.settings.model;
  const double dt = sc.dt();
  switch (a.motor) {
    case MotorPhase::Idle:
    case MotorPhase::Done:
      if (a.held < 0) a.hand = hand_rest(spec, a.body);
      return;
    case MotorPhase::Walking: {
      const Request& r = sc.requests[a.motor_request];
      if (walk_arrived(sc, st, agent, r) || a.path_next >= static_cast<int>(r.path.size())) {
        a.motor = MotorPhase::Done;
        a.motor_progress = 1.0;
        return;
      }
      const Vec2 feet(a.body.feet.x(), a.body.feet.y());
      const Vec2 wp = r.path[a.path_next];
      Vec2 to = wp - feet;
      const double left = to.norm();
      if (left < 1e-6) {
        ++a.path_next;
        return;
      }
      Vec2 dir = to / left;
      // Steer around avoid figures the agent has looked at; unseen ones are walked into.
      for (int f : r.avoid) {
        if (!a.seen[f]) continue;
        const Vec3 c = figure_centre(sc, st, f);
        const Vec2 rel(c.x() - feet.x(), c.y() - feet.y());
        const double along = rel.dot(dir);
        const PlacedShape s = placed_now(sc, st, f);
        const double radius = (s.shape == Shape::Sphere || s.shape == Shape::Cylinder)
                                  ? s.size.x()
                                  : 0.5 * std::hypot(s.size.x(), s.size.y());
        const double clear = radius + p.body_radius_m + 0.1;
        if (along <= 0.0 || along > 2.0) continue;
        const Vec2 perp(-dir.y(), dir.x());
        const double lateral = rel.dot(perp);
        if (std::abs(lateral) >= clear) continue;
        const double side = lateral >= 0.0 ? -1.0 : 1.0;  // pass on the far side
        dir = (dir + side * perp * (clear - std::abs(lateral)) / std::max(along, 0.3)).normalized();
      }
      const double stepm = std::min(spec.walk_speed_mps * dt, left);
      a.body.feet.x() += dir.x() * stepm;
      a.body.feet.y() += dir.y() * stepm;
      a.walk_done_m += stepm;
      if (stepm >= left - 1e-9) ++a.path_next;
      // Turn the body toward the walking direction at a finite rate.
      const double want = deg(std::atan2(-dir.x(), dir.y()));
      const double turn = std::clamp(wrap_deg(want - a.body.heading_deg), -kTurnRate_deg_s * dt, kTurnRate_deg_s * dt);
      a.body.heading_deg = wrap_deg(a.body.heading_deg + turn);
      a.motor_progress = std::min(1.0, a.walk_done_m / a.walk_total_m);
      if (a.held < 0) a.hand = hand_rest(spec, a.body);
      return;
    }
    case MotorPhase::Hand: {
      const Request& r = sc.requests[a.motor_request];
      if (a.path_next == 1 && a.hand_T == 0.0 && a.hand_t == 0.0) {
        // Stage 1: what the action does with the object.
        Vec3 to = a.hand;
        double T = 0.0;
        switch (r.action) {
          case Action::Reach:
            if (r.goal.kind != TargetRef::Kind::None) to = goal_point(sc, st, r.goal);  // Fig. 4.5(e)
            break;
          case Action::PutDown:
            to = goal_point(sc, st, r.goal);
            break;
          case Action::Lift: to = a.hand + Vec3(0, 0, kLift_m); break;
          case Action::Push: to = a.hand + kPushPull_m * direction_from({a.body.heading_deg, 0.0}); break;
          case Action::Pull: to = a.hand - kPushPull_m * direction_from({a.body.heading_deg, 0.0}); break;
          case Action::Grasp: T = kGraspClose_s; break;
          case Action::Walk:
          case Action::Monitor:
          case Action::LimitMonitor:
          case Action::Search:
            break;
        }
        begin_hand(a, to, p.grasp_width_m, p);
        if (T > 0.0) a.hand_T = T;
        if ((to - a.hand).norm() < 1e-9 && T == 0.0) a.hand_T = 1e-9;
      }
      a.hand_t += dt;
      const double u = a.hand_T > 0.0 ? a.hand_t / a.hand_T : 1.0;
      a.hand = a.hand_from + min_jerk(u) * (a.hand_to - a.hand_from);
      // Progress of the whole action: stage 0 is the first half when there are two.
      const bool two = needs_approach(r.action) &&
                       (r.action != Action::Reach || r.goal.kind != TargetRef::Kind::None);
      const double pu = std::clamp(u, 0.0, 1.0);
      a.motor_progress = two ? (a.path_next == 0 ? 0.5 * pu : 0.5 + 0.5 * pu) : pu;
      if (u < 1.0) return;
      if (a.path_next == 0) {
        // At the object: grasp it if the action carries it.
        if (r.object >= 0 && r.action != Action::Reach) {
          a.held = r.object;
          st.figures[r.object].held_by = agent;
          a.held_offset = a.hand - st.figures[r.object].position;
        } else if (r.object >= 0 && r.goal.kind != TargetRef::Kind::None) {
          a.held = r.object;
          st.figures[r.object].held_by = agent;
          a.held_offset = a.hand - st.figures[r.object].position;
        }
        if (!two) {
          a.motor = MotorPhase::Done;
          a.motor_progress = 1.0;
          return;
        }
        a.path_next = 1;
        a.hand_t = a.hand_T = 0.0;
        return;
      }
      // Stage 1 complete: placing actions let go.
      if ((r.action == Action::PutDown || (r.action == Action::Reach && r.goal.kind != TargetRef::Kind::None) ||
           r.action == Action::Push || r.action == Action::Pull) &&
          a.held >= 0) {
        st.figures[a.held].held_by = -1;
        a.held = -1;
      }
      a.motor = MotorPhase::Done;
      a.motor_progress = 1.0;
      return;
    }
  }
}

}  // namespace ava
