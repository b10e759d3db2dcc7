// ava: the command line. Thin: parses arguments and calls the layers.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/conspicuity.hpp"
#include "sim/loader.hpp"
#include "sim/output.hpp"
#include "reports/run_outputs.hpp"
#include "sim/run.hpp"
#include "viz/osmesa_fov.hpp"
#include "viz/png.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

const char* kUsage =
    "usage: ava run SCENARIO --out DIR [--seed N] [--quiet] [--snapshots] [--object-contrast]\n"
    "       ava validate SCENARIO\n"
    "       ava --help | --version\n"
    "\n"
    "Predicts where the agents of SCENARIO look while doing their tasks.\n"
    "\n"
    "commands:\n"
    "  run        simulate and write into DIR the logs (fixations.csv, frames.csv,\n"
    "             run.json) and the statistics (aoi_metrics.csv, glances.csv,\n"
    "             transitions.csv, load.csv, critical_events.csv, summary.json);\n"
    "             prints per AOI glances and dwell, per critical event the verdict\n"
    "  validate   load and check SCENARIO only; prints what it holds\n"
    "\n"
    "options:\n"
    "  --out DIR  output folder (created if missing; files are replaced only when\n"
    "             the run completes)\n"
    "  --seed N   run seed, a non-negative integer (default: the scenario's settings.seed)\n"
    "  --quiet    no table on stdout and no progress on stderr (progress shows\n"
    "             only on a terminal, for runs longer than a second)\n"
    "  --snapshots  write each spontaneous-looking snapshot into DIR/snapshots/:\n"
    "             AGENT_fFRAME_view.png, _conspicuity.png and _points.png\n"
    "  --object-contrast  spontaneous looking by object-level colour contrast\n"
    "             instead of the rendered snapshot (faster, coarser)\n"
    "\n"
    "exit codes: 0 done, 1 a check failed, 2 bad input or usage, 3 internal error\n";

int usage_error(const std::string& msg) {
  std::cerr << "ava: " << msg << " (try 'ava --help')\n";  // one line, like every other message
  return kExitBadInput;
}

std::optional<std::uint64_t> parse_seed(const std::string& s) {
  if (s.empty() || s.size() > 20) return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno == ERANGE || *end) return std::nullopt;
  return v;
}

int report(const ava::ScenarioError& e) {
  std::cerr << e.what() << "\n";
  return kExitBadInput;
}

int cmd_validate(const std::vector<std::string>& args) {
  if (args.size() != 1) return usage_error("validate takes one SCENARIO");
  try {
    const ava::Scenario sc = ava::load_scenario(args[0]);
    std::cout << sc.path << ": ok: " << sc.agents.size() << " agent(s), " << sc.figures.size() - sc.agents.size()
              << " figure(s), " << sc.requests.size() << " request(s), " << sc.frame_count() << " frame(s) at most at "
              << sc.settings.frame_rate_hz << " Hz\n";
    return kExitOk;
  } catch (const ava::ScenarioError& e) {
    return report(e);
  }
}

int cmd_run(const std::vector<std::string>& args) {
  std::optional<std::string> scenario, out;
  std::optional<std::uint64_t> seed;
  bool quiet = false, snapshots = false, object_contrast = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out" || a == "--seed") {
      if (i + 1 >= args.size()) return usage_error(a + " needs a value");
      const std::string& v = args[++i];
      if (v.rfind("--", 0) == 0) return usage_error(a + " needs a value, got option '" + v + "'");
      if (a == "--out") {
        out = v;
      } else if (!(seed = parse_seed(v))) {
        return usage_error("--seed expects a non-negative integer, got '" + v + "'");
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--snapshots") {
      snapshots = true;
    } else if (a == "--object-contrast") {
      object_contrast = true;
    } else if (a.rfind("--", 0) == 0) {
      return usage_error("unknown option '" + a + "'");
    } else if (!scenario) {
      scenario = a;
    } else {
      return usage_error("unexpected argument '" + a + "'");
    }
  }
  if (!scenario) return usage_error("run needs a SCENARIO");
  if (snapshots && object_contrast) return usage_error("--snapshots needs the rendered snapshot, not --object-contrast");
  if (!out) return usage_error("run needs --out DIR");
  ava::Scenario sc;
  try {
    sc = ava::load_scenario(*scenario);
  } catch (const ava::ScenarioError& e) {
    return report(e);
  }
  std::error_code ec;
  if (fs::exists(*out, ec) && !fs::is_directory(*out, ec))
    return usage_error("--out " + *out + " exists and is not a folder");
  const bool created = !fs::exists(*out, ec);
  if (created && !fs::create_directories(*out, ec)) {
    std::cerr << "ava: cannot create " << *out << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  const bool progress = !quiet && isatty(STDERR_FILENO);
  const fs::path snap_dir = fs::path(*out) / "snapshots";
  try {
    // The field of view spontaneous looking asks for: the OSMesa snapshot
    // unless the object-level measure was asked for.
    std::unique_ptr<ava::viz::OsmesaFieldOfView> fov;
    if (!object_contrast) {
      ava::viz::SnapshotSink sink;
      if (snapshots) {
        fs::create_directories(snap_dir);
        sink = [&sc, snap_dir](int agent, std::int64_t frame, const ava::viz::Snapshot& snap,
                               const ava::viz::ContrastPass& contrast, std::span<const ava::viz::Pick> picks) {
          char name[64];
          std::snprintf(name, sizeof name, "_f%06lld", static_cast<long long>(frame));
          ava::viz::write_snapshot_pngs((snap_dir / (sc.agents[agent].name + name)).string(), snap, contrast, picks);
        };
      }
      try {
        fov = std::make_unique<ava::viz::OsmesaFieldOfView>(sc, sink);
      } catch (const ava::viz::MeshError& e) {
        std::cerr << sc.path << ": " << e.what() << "\n";
        if (created) fs::remove_all(*out, ec);
        return kExitBadInput;
      }
    }
    ava::RunWriter writer(sc, *out);
    ava::reports::RunStatistics stats(sc);
    const auto t0 = std::chrono::steady_clock::now();  // progress display only, never the simulation
    auto last = t0;
    bool shown = false;
    const std::int64_t total = sc.frame_count();
    const ava::SimState st = ava::run_scenario(sc, seed.value_or(sc.settings.seed), fov.get(),
                                               [&](const ava::SimState& s, const ava::FrameLog& log) {
                                                 writer.on_frame(log);
                                                 stats.on_frame(log);
                                                 if (!progress) return;
                                                 const auto now = std::chrono::steady_clock::now();
                                                 if (now - t0 < std::chrono::seconds(1) ||
                                                     now - last < std::chrono::milliseconds(200))
                                                   return;
                                                 last = now;
                                                 shown = true;
                                                 std::fprintf(stderr, "\rava: frame %lld of at most %lld",
                                                              static_cast<long long>(s.frame),
                                                              static_cast<long long>(total));
                                               });
    if (shown) std::fprintf(stderr, "\n");
    stats.finish(st.time_s);
    ava::reports::write_files_atomically(*out, stats.files());
    writer.commit(st, st.fov ? st.fov->name() : "none");
    if (!quiet) std::cout << stats.table();
  } catch (const std::exception& e) {
    std::cerr << "ava: run failed: " << e.what() << "\n";
    if (created) fs::remove_all(*out, ec);
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("no command given");
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (cmd == "--version") {
    std::cout << "ava " AVA_VERSION "\n";
    return kExitOk;
  }
  if (cmd == "run") return cmd_run(args);
  if (cmd == "validate") return cmd_validate(args);
  return usage_error("unknown command '" + cmd + "'");
}
