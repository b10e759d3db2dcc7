// Critical events (issue 4 section 3): for each onset, whether the agent
// fixated what it had to within the deadline, the latency, and what it looked
// at instead; collisions as failures. Standard library only.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/log.hpp"

namespace ava::analysis {

/// One onset of a critical event, as the simulator recorded it.
struct EventOnset {
  std::string name;
  std::string agent;
  double onset_s = 0.0;
  double deadline_s = 1.0;                ///< s after the onset
  std::vector<std::string> look_at;       ///< figures and sites (groups already expanded)
};

struct CriticalOutcome {
  std::string name, agent;
  double onset_s = 0.0, deadline_s = 0.0;
  bool attended = false;
  std::optional<double> latency_ms;       ///< onset to the start of the first fixation on look_at, if within the deadline
  std::vector<std::string> looked_at_instead;  ///< targets fixated between onset and deadline, in order, when unattended
};

struct Collision {
  std::string agent, figure;
  double time_s = 0.0;
};

/// Outcome of each onset. A fixation already in progress on look_at at the
/// onset attends it with latency 0 (the agent is looking at it).
std::vector<CriticalOutcome> critical_outcomes(const std::vector<Fixation>& fixations,
                                               const std::vector<EventOnset>& onsets);

/// critical_events.csv: `event,agent,onset_s,deadline_s,attended,latency_ms,looked_at_instead`
/// then one `collision` row per collision (`collision,agent,time_s,,failure,,figure`).
std::string critical_events_csv(const std::vector<CriticalOutcome>& outcomes, const std::vector<Collision>& collisions);

}  // namespace ava::analysis
