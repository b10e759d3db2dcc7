#include "reports/log_statistics.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/aoi.hpp"
#include "analysis/csv_out.hpp"
#include "analysis/glances.hpp"
#include "analysis/log.hpp"

namespace ava::reports {
namespace {

/// The text of a JSON member `"key": value` of run.json (which AVA writes one
/// member per line), or empty. Returns its line number too.
std::string member(const std::string& json, const std::string& key, int& line) {
  const std::string k = "\"" + key + "\": ";
  const auto pos = json.find(k);
  if (pos == std::string::npos) return "";
  line = 1 + static_cast<int>(std::count(json.begin(), json.begin() + static_cast<long>(pos), '\n'));
  auto end = json.find_first_of(",\n}", pos + k.size());
  std::string v = json.substr(pos + k.size(), end - pos - k.size());
  if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
  return v;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> statistics_from_logs(const std::string& run_dir,
                                                                      const std::string& version) {
  namespace fs = std::filesystem;
  const std::string run_json = (fs::path(run_dir) / "run.json").string();
  std::ifstream in(run_json, std::ios::binary);
  if (!in) throw analysis::LogError(run_json, 0, 0, "cannot read: expected the run.json of an `ava run` output folder");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  int line = 1;
  if (member(json, "program", line) != "ava")
    throw analysis::LogError(run_json, 1, 1, "not an AVA run.json (expected \"program\": \"ava\")");
  const std::string v = member(json, "version", line);
  if (v != version)
    throw analysis::LogError(run_json, line, 3,
                             "this run was written by AVA " + (v.empty() ? std::string("(unknown)") : v) +
                                 "; this is AVA " + version + ": run it again with this version");
  const std::string dur = member(json, "duration_s", line);
  char* end = nullptr;
  const double run_s = std::strtod(dur.c_str(), &end);
  if (dur.empty() || *end || !(run_s > 0))
    throw analysis::LogError(run_json, line, 3, "expected \"duration_s\": a positive number of seconds");
  const auto fx = analysis::read_fixations_csv((fs::path(run_dir) / "fixations.csv").string());
  const auto aois = analysis::default_aois(fx);
  return {{"aoi_metrics.csv", analysis::aoi_metrics_csv(analysis::all_aoi_metrics(fx, aois, run_s))},
          {"glances.csv", analysis::glances_csv(analysis::all_glances(fx, aois))},
          {"transitions.csv", analysis::transitions_csv(analysis::all_transitions(fx, aois))}};
}

}  // namespace ava::reports
