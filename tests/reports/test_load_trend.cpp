// How it fails (issue 4 section 6, seed 4.3.2): the road crossing with one,
// two, three and four concurrent monitoring tasks (the road, then a phone, a
// shop window, a companion). The probability that the car within 5 m goes
// unattended rises with the load, significantly, over many seeds.
#include <gtest/gtest.h>

#include <cmath>

#include "reports/run_outputs.hpp"
#include "sim/loader.hpp"
#include "sim/run.hpp"

using namespace ava;

namespace {

struct Rate {
  int unattended = 0, runs = 0;
  double p() const { return static_cast<double>(unattended) / runs; }
};

Rate unattended_rate(int load, int seeds) {
  const Scenario sc = load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/load/road_crossing_load" +
                                    std::to_string(load) + ".yaml");
  Rate r;
  for (int seed = 1; seed <= seeds; ++seed) {
    reports::RunStatistics stats(sc);
    const SimState st = run_scenario(sc, seed, nullptr, [&](const SimState&, const FrameLog& l) { stats.on_frame(l); });
    stats.finish(st);
    const auto m = stats.metrics();
    EXPECT_EQ(m.at("critical_events.total"), 1.0) << "load " << load << " seed " << seed;
    r.unattended += m.at("critical_events.car_close.unattended") > 0.5;
    ++r.runs;
  }
  return r;
}

/// Two-proportion z statistic (pooled), for "b is larger than a".
double z(const Rate& a, const Rate& b) {
  const double p = static_cast<double>(a.unattended + b.unattended) / (a.runs + b.runs);
  const double se = std::sqrt(p * (1 - p) * (1.0 / a.runs + 1.0 / b.runs));
  return se > 0 ? (b.p() - a.p()) / se : (b.p() > a.p() ? 1e9 : 0.0);
}

}  // namespace

TEST(LoadTrend, TheCarGoesUnattendedMoreOftenAsTheTasksPileUp) {
  constexpr int kSeeds = 200;
  Rate r[4];
  for (int k = 0; k < 4; ++k) r[k] = unattended_rate(k + 1, kSeeds);
  for (int k = 0; k + 1 < 4; ++k) {
    EXPECT_LT(r[k].p(), r[k + 1].p()) << "load " << k + 1 << " -> " << k + 2;
    // Each step up is significant at the 1 % level, one-sided (z > 2.33).
    EXPECT_GT(z(r[k], r[k + 1]), 2.33) << "load " << k + 1 << ": " << r[k].p() << ", load " << k + 2 << ": "
                                       << r[k + 1].p();
  }
}
