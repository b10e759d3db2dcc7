#include "app/run_monte_carlo.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "io/output.hpp"
#include "reports/monte_carlo.hpp"
#include "reports/run_outputs.hpp"
#include "reports/sweep.hpp"
#include "sim/loader.hpp"
#include "viz/osmesa_fov.hpp"
#include "viz/scene_mesh.hpp"

namespace fs = std::filesystem;

namespace ava::app {

int run_monte_carlo_command(const MonteCarloArgs& a) {
  // Every scenario first (one per --set value), so bad input stops before any run.
  std::vector<std::pair<std::string, Scenario>> scenarios;
  std::string file_sha256;  // of the file itself; empty without --set (the scenario's own)
  try {
    if (a.set) {
      reports::SweepSpec spec;
      try {
        spec = reports::parse_sweep(*a.set);
      } catch (const reports::SweepError& e) {
        std::cerr << "ava: --set " << e.what() << " (try 'ava --help')\n";
        return 2;
      }
      file_sha256 = load_scenario(a.scenario).sha256;  // the file itself must be good before any override
      for (const std::string& v : spec.values) {
        const std::string label = spec.path + "=" + v;
        try {
          scenarios.emplace_back(label, reports::load_with_override(a.scenario, spec.path, v));
        } catch (const reports::SweepError& e) {
          std::cerr << "ava: --set " << label << ": " << e.what() << "\n";
          return 2;
        } catch (const ScenarioError& e) {
          std::cerr << "ava: --set " << label << ": " << e.message() << "\n";
          return 2;
        }
      }
    } else {
      scenarios.emplace_back("", load_scenario(a.scenario));
    }
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }

  std::error_code ec;
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) {
    std::cerr << "ava: --out " << a.out << " exists and is not a folder (try 'ava --help')\n";
    return 2;
  }
  std::unique_ptr<io::OutputLock> lock;  // owned until the end: a second writer gets exit 2
  try {
    lock = std::make_unique<io::OutputLock>(a.out);
  } catch (const io::BusyError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const io::WriteError& e) {
    std::cerr << "ava: " << e.what() << "\n";
    return 4;
  }
  const bool created = lock->created();
  const bool progress = !a.quiet && isatty(STDERR_FILENO);
  std::vector<reports::MonteCarloBlock> blocks;
  // Kept runs go to a folder of this process's own, renamed to runs/ together with
  // monte_carlo.json: an interrupted run leaves the previous runs/ and result whole.
  const fs::path runs_dir = fs::path(a.out) / "runs", runs_new = fs::path(a.out) / io::temp_name(".runs"),
                 runs_old = fs::path(a.out) / io::temp_name(".runs.old");
  const io::TempGuard runs_new_guard(runs_new.string()), runs_old_guard(runs_old.string());
  struct RemoveOnExit {  // an error leaves no half-made runs folder either
    fs::path p;
    ~RemoveOnExit() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } const remove_new{runs_new};
  try {
    for (std::size_t b = 0; b < scenarios.size(); ++b) {
      const Scenario& sc = scenarios[b].second;
      reports::MonteCarloOptions opt;
      opt.first_seed = a.seed.value_or(sc.settings.seed);
      opt.runs = a.runs;
      opt.jobs = a.jobs;
      if (!a.object_contrast)
        // One OSMesa field of view (and context) per worker thread, made in that thread.
        opt.make_fov = [](const Scenario& s) -> std::unique_ptr<FieldOfView> {
          return std::make_unique<viz::OsmesaFieldOfView>(s);
        };
      if (a.keep_runs) {
        fs::path dir = runs_new;
        if (a.set) dir /= "set_" + std::to_string(b);
        opt.keep_runs_dir = dir.string();
      }
      if (progress)
        std::cerr << "ava: " << (scenarios[b].first.empty() ? "" : scenarios[b].first + ": ") << a.runs
                  << " run(s) on " << a.jobs << " thread(s)\n";
      blocks.push_back({scenarios[b].first, opt.first_seed, reports::run_monte_carlo(sc, opt)});
    }
    reports::StagedFiles staged(a.out, {{"monte_carlo.csv", reports::monte_carlo_csv(blocks)},
                                        {"monte_carlo.json", reports::monte_carlo_json(scenarios[0].second, blocks, file_sha256)}});
    {
      // One set: the result, and runs/ of these runs only (an older runs/ would not match it).
      io::CommitGuard commit;
      staged.rename_all();
      if (fs::exists(runs_dir)) fs::rename(runs_dir, runs_old);
      if (a.keep_runs) fs::rename(runs_new, runs_dir);
    }
    fs::remove_all(runs_old);
  } catch (const viz::MeshError& e) {
    std::cerr << scenarios[0].second.path << ": " << e.what() << "\n";
    if (created) fs::remove_all(a.out, ec);
    return 2;
  } catch (const io::WriteError& e) {
    std::cerr << "ava: " << e.what() << "\n";
    if (created) fs::remove_all(a.out, ec);
    return 4;
  } catch (const fs::filesystem_error& e) {
    std::cerr << "ava: could not write " << e.path1().string() << ": " << e.code().message() << "\n";
    if (created) fs::remove_all(a.out, ec);
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "ava: run failed: " << e.what() << "\n";
    if (created) fs::remove_all(a.out, ec);
    return 3;
  }
  if (!a.quiet) std::cout << reports::monte_carlo_table(blocks);
  return 0;
}

}  // namespace ava::app
