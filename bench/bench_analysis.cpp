// Statistics over the logs (issue 4 section 8): the metrics of one hour of
// logs at 30 Hz in under 1 s. The hour is made by the simulator itself: the
// park walk's agents, run for 3600 s.
#include <benchmark/benchmark.h>

#include <string>

#include "analysis/aoi.hpp"
#include "analysis/csv_out.hpp"
#include "analysis/glances.hpp"
#include "analysis/log.hpp"
#include "reports/run_outputs.hpp"
#include "sim/loader.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"

namespace {

using namespace ava;

/// An hour of an agent walking back and forth across a street with a light,
/// a passing car loop and things to look at, as fixations.csv text.
const std::string& hour_of_fixations() {
  static const std::string text = [] {
    const Scenario sc = load_scenario_text(R"(ava: 1
settings: {frame_rate: 30, duration: 3600}
world:
  figures:
    - {name: floor, shape: plane, size: [200, 200], position: [0, 0, 0], color: [0.5, 0.5, 0.5]}
    - name: light
      shape: box
      size: [0.3, 0.3, 3]
      position: [-2, 3, 0]
      sites: {lamp: [0, -0.2, 2.6]}
      states: {schedule: [[0, green], [20, yellow], [25, red]], cycle: 40}
    - {name: kiosk, shape: box, size: [2, 2, 2.5], position: [6, 8, 0], color: [0.2, 0.6, 0.3]}
    - {name: bin, shape: cylinder, radius: 0.3, height: 1, position: [-4, 6, 0], color: [0.9, 0.5, 0.1]}
    - name: car
      shape: box
      size: [4, 1.8, 1.4]
      color: [0.8, 0.1, 0.1]
      motion: {waypoints: [{t: 0, position: [40, 1, 0]}, {t: 5, position: [-40, 1, 0]}, {t: 12, position: [40, 1, 0]}], loop: true}
agents:
  - {name: al, position: [0, -10], seed: 3}
requests:
  - {action: monitor, object: light, sites: [lamp], threshold: 60, limit: 'state(light) == "yellow"', limit_threshold: 30}
  - {action: monitor, object: car, threshold: 90, mode: parallel}
)",
                                           "hour.yaml");
    std::string fx = std::string(kFixationsHeader) + "\n";
    run_scenario(sc, 1, nullptr, [&](const SimState&, const FrameLog& log) {
      for (const FixationRecord& r : log.fixations) {
        char b[256];
        std::snprintf(b, sizeof b, "al,%lld,%lld,%.4f,%.4f,%.1f,%s,%s,%s,%s,%.4f,%.4f,%.4f,0,0,0,0\n",
                      static_cast<long long>(r.start_frame), static_cast<long long>(r.end_frame), r.start_s, r.end_s,
                      (r.end_s - r.start_s) * 1000, target_name(sc, r.entry, r.landed, r.point).c_str(),
                      to_string(r.entry.kind), to_string(r.entry.level), to_string(r.entry.source), r.point.x(),
                      r.point.y(), r.point.z());
        fx += b;
      }
    });
    return fx;
  }();
  return text;
}

void BM_MetricsOfOneHour(benchmark::State& state) {
  const std::string& text = hour_of_fixations();
  std::size_t fixations = 0;
  for (auto _ : state) {
    const auto fx = analysis::read_fixations_text(text, "hour.csv");
    const auto aois = analysis::default_aois(fx);
    const auto metrics = analysis::all_aoi_metrics(fx, aois, 3600.0);
    const auto glances = analysis::all_glances(fx, aois);
    const auto trans = analysis::all_transitions(fx, aois);
    const auto shares = analysis::time_shares(fx, 3600.0);
    const std::string out = analysis::aoi_metrics_csv(metrics) + analysis::glances_csv(glances) +
                            analysis::transitions_csv(trans);
    benchmark::DoNotOptimize(out.data());
    fixations = fx.size();
  }
  state.counters["fixations"] = static_cast<double>(fixations);
}

}  // namespace

BENCHMARK(BM_MetricsOfOneHour)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
