// GazeNet (seed Fig. 4.3): three-level precedence, the probability D of
// looking at PList while IntentionList is busy, and the timing of shifts.
#include <gtest/gtest.h>

#include <cmath>

#include "run_fixture.hpp"
#include "sim/gazenet.hpp"
#include "sim/headeye.hpp"

using namespace ava;
using namespace ava::testing;

namespace {

/// A monitor posts the bulb at frame 6 while a ball moving in the periphery
/// goes on PList at frame 6 (0.15 s after its first frame in view): the first
/// decision with both lists busy comes right then.
std::string busy(double d) {
  return base_world("    - name: ball\n      shape: sphere\n      radius: 0.2\n      color: [1, 1, 0]\n"
                    "      motion: {path: [[5, 8.66, 1], [25, 8.66, 1]], speed: 3}\n",
                    ", distractibility: " + std::to_string(d), "  duration: 3\n") +
         "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 200, first_post: 6}\n";
}

/// The first fixation that is not spontaneous: intentional or exogenous.
std::string first_task_level(const RunResult& r) {
  for (const auto& f : r.of(0))
    if (f.level != "spontaneous") return f.level;
  return "";
}

}  // namespace

TEST(GazeNet, IntentionListComesFirstWhenDistractibilityIsZero) {
  const Scenario sc = load(busy(0.0));
  for (int seed = 1; seed <= 20; ++seed) EXPECT_EQ(first_task_level(run(sc, seed)), "intentional") << seed;
}

TEST(GazeNet, PListWinsWhenDistractibilityIsOne) {
  const Scenario sc = load(busy(1.0));
  for (int seed = 1; seed <= 20; ++seed) EXPECT_EQ(first_task_level(run(sc, seed)), "exogenous") << seed;
}

TEST(GazeNet, PListWinsWithProbabilityD) {
  // 400 seeds at D = 0.3: binomial mean 120, sd 9.2; 4 sd either side.
  const Scenario sc = load(busy(0.3));
  int exo = 0;
  for (int seed = 1; seed <= 400; ++seed) exo += first_task_level(run(sc, seed)) == "exogenous";
  EXPECT_GT(exo, 120 - 37);
  EXPECT_LT(exo, 120 + 37);
}

TEST(GazeNet, SpontaneousLookingOnlyWhenBothListsAreEmpty) {
  const RunResult r = run(load(busy(0.3)), 7);
  for (const auto& f : r.frames) {
    EXPECT_EQ(f.spontaneous, f.intention.empty() && f.plist.empty()) << "frame " << f.frame;
  }
  // Spontaneous glances happen, and tasks interrupt them.
  int spont = 0, task = 0;
  for (const auto& f : r.of(0)) {
    spont += f.level == "spontaneous";
    task += f.level == "intentional";
  }
  EXPECT_GT(spont, 0);
  EXPECT_GT(task, 0);
}

TEST(GazeNet, TheProgramIsTheExpressLatencyPlusCompetingItems) {
  // A saccade program (decision to onset) has the express latency, 110 ms (Fischer and
  // Ramsperger 1984), plus 5 ms per competing list item (seed ch. 3; Kveraga et al. 2002).
  const Scenario task = load(base_world("", ", distractibility: 0", "  model: {latency_cv: 0}\n") +
                             "requests:\n  - {action: monitor, object: lamp, sites: [bulb]}\n");
  SimState st2 = make_state(task, 1);
  GazeEntry e;
  e.level = Level::Intentional;
  double inflation = -1;
  EXPECT_DOUBLE_EQ(mean_latency_s(task, st2, 0, e, &inflation), 0.110);
  EXPECT_DOUBLE_EQ(inflation, 0.0);
  GazeEntry other = e;
  other.kind = TargetKind::Figure;
  for (int i = 0; i < 3; ++i) {
    other.index = i;
    st2.agents[0].intention.post(other);
  }
  EXPECT_NEAR(mean_latency_s(task, st2, 0, e, &inflation), 0.125, 1e-12);
  EXPECT_NEAR(inflation, 0.015, 1e-12);
}

TEST(GazeNet, FirstSaccadeLeavesAfterTheLatency) {
  // The bulb posted at frame 0 reaches eyes still on their initial line of sight
  // (target none, attention disengaged): an express saccade leaves 0.110 s later, at
  // that event time.
  const Scenario sc = load(base_world("", ", distractibility: 0", "  model: {latency_cv: 0}\n") +
                           "requests:\n  - {action: monitor, object: lamp, sites: [bulb]}\n");
  const RunResult r = run(sc, 1);
  const auto fx = r.of(0);
  ASSERT_GE(fx.size(), 2u);
  EXPECT_EQ(fx[0].target, "none");
  EXPECT_EQ(fx[0].source, "none");
  EXPECT_EQ(fx[0].start, 0);
  EXPECT_DOUBLE_EQ(fx[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(fx[0].end_s, 0.110);
  EXPECT_EQ(fx[0].end, 4);  // the step of frame 4 holds (0.1, 0.1333 s]
  EXPECT_EQ(r.at(0).target, "none");
  EXPECT_EQ(r.at(3).target, "none");
  EXPECT_EQ(r.at(4).target, "");  // in flight
  // It lands after the main-sequence duration of its amplitude, at that time.
  EXPECT_EQ(fx[1].target, "lamp.bulb");
  const double amp = angle_between_deg(Vec3(2, 8 - 0.08, 1.8 - 1.65), Vec3(0, 1, 0));
  const double dur = saccade_duration_s(amp, sc.settings.model);
  EXPECT_NEAR(fx[1].saccade_start_s, 0.110, 1e-12);
  EXPECT_NEAR(fx[1].start_s, std::round((0.110 + dur) * 1000.0) / 1000.0, 1e-12);
  EXPECT_EQ(fx[1].start, static_cast<std::int64_t>(std::ceil(fx[1].start_s * 30 - 1e-9)));
  EXPECT_GT(fx[1].start_s - fx[0].end_s, 0.020) << "no saccade is logged as 0 ms";
}

TEST(GazeNet, FixationsLastAtLeastTheProgramFloor) {
  // A fixation that begins at its landing and ends with a decided saccade to another
  // target lasts its timer and a program: at least min_latency_s (80 ms).
  const Scenario& sc = load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/road_crossing.yaml");
  int checked = 0;
  for (int seed = 1; seed <= 5; ++seed) {
  const auto fx = run(sc, seed).of(0);
  ASSERT_GT(fx.size(), 5u);
  for (std::size_t i = 0; i + 1 < fx.size(); ++i) {
    if (fx[i].start_s != fx[i].landing_s || fx[i + 1].target == fx[i].target ||
        fx[i].end_s != fx[i + 1].saccade_start_s)
      continue;
    EXPECT_GE(fx[i].end_s - fx[i].start_s, sc.settings.model.min_latency_s - 1e-9)
        << fx[i].target << " at " << fx[i].start_s << ", seed " << seed;
    ++checked;
  }
  }
  EXPECT_GE(checked, 40);
}

TEST(GazeNet, LargeShiftsTurnTheHeadSmallOnesDoNot) {
  // The right side of the road, 75 degrees to the right, is looked at with the head turned right.
  const Scenario sc = load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/road_crossing.yaml");
  int car = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const RunResult r = run(sc, seed);
    for (const auto& f : r.of(0)) {
      if (f.target == "road.right" && f.point.x() > 10) {
        EXPECT_LT(f.head_pan, -20.0) << "seed " << seed;  // right is negative pan
        ++car;
      }
    }
  }
  EXPECT_GE(car, 3);
}
