// The per-frame step (MuJoCo's mj_step): a fixed model in, mutable state out,
// in a fixed sequence of stages:
//   1. world     figures move, states change            (world.cpp)
//   2. perceive  motion sensor fills PList               (nets.cpp)
//   3. nets post task queue manager, nets -> IntentionList (nets.cpp)
//   4. GazeNet   arbitration, timing, head-eye           (gazenet.cpp)
//   5. motor     walking and hands                       (motor.cpp)
//   6. events    critical events, collisions, frame records, ended fixations
// No heap allocation happens inside step(): everything is sized by make_state().
#pragma once
#include <cstdint>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/state.hpp"

namespace ava {

class FieldOfView;

/// One fixation: gaze held on one target, from the landing of the saccade
/// (start_frame, inclusive) to the start of the next one (end_frame, exclusive).
struct FixationRecord {
  int agent = -1;
  GazeEntry entry;
  int landed = -1;             ///< figure the fixation point lies on (-1: none)
  std::int64_t start_frame = 0, end_frame = 0;
  double start_s = 0.0, end_s = 0.0;
  Vec3 point = Vec3::Zero();   ///< target point at landing, world, m
  HeadEyeState he;             ///< joint angles at landing
};

/// One agent in one frame.
struct AgentFrame {
  Vec3 feet = Vec3::Zero();
  bool has_target = false;     ///< false during saccades and before the first fixation
  GazeEntry target;
  int landed = -1;
  bool spontaneous = false;    ///< both lists empty: spontaneous looking active
  bool nothing_new = false;    ///< spontaneous looking found nothing in view it may look at
  int list_begin = 0;          ///< IntentionList then PList entries in FrameLog::entries
  int intention_count = 0;
  int plist_count = 0;
  HeadEyeState he;
  double inflation_s = 0.0;    ///< response-time inflation of the latest latency
  double demanded_rate_hz = 0.0;  ///< sum over monitored sites of 1 / their threshold now (monitors and locomotion)
  int active_nets = 0;
  GazePhase phase = GazePhase::Start;
};

/// Something that happened this frame that the statistics need (issue 4).
struct EventRecord {
  enum class Kind : std::uint8_t {
    CriticalOnset,  ///< a critical event's condition became true
    CriticalEnd,    ///< and false again
    Collision,      ///< an agent's body touched a moving figure or an avoid figure of its walk
  };
  Kind kind = Kind::CriticalOnset;
  int index = -1;   ///< critical event (Scenario::critical_events) or the figure touched
  int agent = -1;
  std::int64_t frame = 0;
  double time_s = 0.0;
};

struct FrameLog {
  std::int64_t frame = 0;
  double time_s = 0.0;
  std::vector<AgentFrame> agents;
  std::vector<GazeEntry> entries;         ///< list contents, as displayed (attended entry first)
  std::vector<FixationRecord> fixations;  ///< fixations that ended this frame
  std::vector<EventRecord> events;        ///< critical onsets/ends and collisions of this frame
};

/// Allocates the state for a run: figures at their start, agents at their start
/// poses, nets built, lists reserved. `fov` (not owned) replaces the object-level
/// conspicuity for spontaneous looking; nullptr uses ObjectContrastFieldOfView.
SimState make_state(const Scenario& sc, std::uint64_t seed, FieldOfView* fov = nullptr);

/// A FrameLog with room for every agent's lists, so step() never grows it.
FrameLog make_frame_log(const Scenario& sc, const SimState& st);

/// Advances one frame. Sets st.finished when the run is over (duration, end
/// condition, or every request done when neither is set).
void step(const Scenario& sc, SimState& st, FrameLog& log);

/// Closes the fixations in progress (call once after the last step).
void finish_run(const Scenario& sc, SimState& st, FrameLog& log);

}  // namespace ava
