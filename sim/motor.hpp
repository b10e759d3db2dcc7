// The motor side, only as good as the eyes need: walking along the planned path
// at the agent's speed, steering around avoid figures it has seen (and only
// those); hand movements whose duration follows Fitts' law.
#pragma once
#include "sim/scenario.hpp"
#include "sim/state.hpp"

namespace ava {

/// Walk, reach, grasp, lift, put down, pull, push have a motor activity;
/// monitor, limit monitor and search do not.
bool has_motor(Action a);

/// Fitts' law movement time, MT = a + b log2(2D / W), seconds (Fitts 1954).
/// Distances below W/2 take the intercept alone.
double fitts_time_s(double distance_m, double width_m, const ModelParameters& p);

/// Where the hand rests and where the shoulder is, world.
Vec3 hand_rest(const AgentSpec& spec, const BodyPose& body);
Vec3 shoulder(const AgentSpec& spec, const BodyPose& body);

void start_motor(const Scenario& sc, SimState& st, int agent, int request);
/// Advances the agent's motor activity one frame; sets motor_progress and,
/// when it completes, MotorPhase::Done.
void motor_step(const Scenario& sc, SimState& st, int agent);

/// Where a walk request ends: within stop_distance of the goal.
bool walk_arrived(const Scenario& sc, const SimState& st, int agent, const Request& r);

}  // namespace ava
