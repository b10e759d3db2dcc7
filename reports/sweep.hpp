// Parameter sweeps for `ava run --set PATH=V1,V2,...`: a scenario file with
// one scalar overridden at the YAML level, then loaded as usual.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace ava::reports {

/// A --set that cannot be applied (path missing, not a scalar, bad syntax).
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepSpec {
  std::string path;                 ///< e.g. agents.stanley.distractibility
  std::vector<std::string> values;  ///< e.g. 0.1, 0.3, 0.5
};

/// Parses "PATH=V1,V2,..."; throws SweepError.
SweepSpec parse_sweep(const std::string& arg);

/// `text` (a scenario's YAML) with the scalar at `path` replaced by `value`.
/// The path walks mapping keys; in a list of named items a component selects
/// the item whose `name:` equals it (agents.stanley -> the agents item named
/// stanley); a numeric component indexes a list. Throws SweepError.
std::string override_yaml(const std::string& text, const std::string& path, const std::string& value);

/// Reads `scenario_path`, overrides, loads with load_scenario_text. Throws
/// SweepError for the path, ScenarioError when the loader rejects the value.
Scenario load_with_override(const std::string& scenario_path, const std::string& path, const std::string& value);

}  // namespace ava::reports
