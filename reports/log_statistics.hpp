// Statistics of a run from its logs alone (`ava analyze RUN_DIR`): reads
// fixations.csv and run.json, checks they come from this version of AVA and
// are whole, and computes the AOI metrics, glances and transitions over the
// targets the log names (every target and every figure of a site target).
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace ava::reports {

/// File name -> contents: aoi_metrics.csv, glances.csv, transitions.csv.
/// Throws analysis::LogError (file:line:column) for a truncated log, a log or
/// run.json from another version, or one that is not AVA's.
std::vector<std::pair<std::string, std::string>> statistics_from_logs(const std::string& run_dir,
                                                                      const std::string& version);

}  // namespace ava::reports
