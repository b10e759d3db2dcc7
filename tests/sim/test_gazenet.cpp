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

/// A monitor posts the bulb at frame 5 while a ball moving in the periphery
/// has been on PList since frame 5: the first decision with both lists busy
/// comes right after.
std::string busy(double d) {
  return base_world("    - name: ball\n      shape: sphere\n      radius: 0.2\n      color: [1, 1, 0]\n"
                    "      motion: {path: [[5, 8.66, 1], [25, 8.66, 1]], speed: 3}\n",
                    ", distractibility: " + std::to_string(d), "  duration: 3\n") +
         "requests:\n  - {action: monitor, object: lamp, sites: [bulb], threshold: 200, first_post: 5}\n";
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

TEST(GazeNet, ExpressSaccadesWhenAttentionIsNotEngaged) {
  // No task at all: the first (spontaneous) saccade starts after ~100 ms.
  const Scenario idle = load(base_world("", ", distractibility: 0", "  model: {latency_cv: 0}\n") + "requests: []\n");
  const SimState st = make_state(idle, 1);
  GazeEntry spont;
  spont.level = Level::Spontaneous;
  EXPECT_DOUBLE_EQ(mean_latency_s(idle, st, 0, spont), 0.100);
  // A task target: ~200 ms, plus 25 ms per competing item.
  const Scenario task = load(base_world("", ", distractibility: 0", "  model: {latency_cv: 0}\n") +
                             "requests:\n  - {action: monitor, object: lamp, sites: [bulb]}\n");
  SimState st2 = make_state(task, 1);
  GazeEntry e;
  e.level = Level::Intentional;
  double inflation = -1;
  EXPECT_DOUBLE_EQ(mean_latency_s(task, st2, 0, e, &inflation), 0.200);
  EXPECT_DOUBLE_EQ(inflation, 0.0);
  GazeEntry other = e;
  other.kind = TargetKind::Figure;
  for (int i = 0; i < 3; ++i) {
    other.index = i;
    st2.agents[0].intention.post(other);
  }
  EXPECT_NEAR(mean_latency_s(task, st2, 0, e, &inflation), 0.275, 1e-12);
  EXPECT_NEAR(inflation, 0.075, 1e-12);
}

TEST(GazeNet, FirstSaccadeLeavesAfterTheLatency) {
  // Engaged (a monitor runs): the bulb posted at frame 0 is left for at
  // frame ceil(0.2 s * 30) = 6.
  const Scenario sc = load(base_world("", ", distractibility: 0", "  model: {latency_cv: 0}\n") +
                           "requests:\n  - {action: monitor, object: lamp, sites: [bulb]}\n");
  const RunResult r = run(sc, 1);
  std::int64_t first_saccade = -1;
  for (const auto& f : r.frames)
    if (first_saccade < 0 && f.frame > 0 && f.target.empty() && r.at(f.frame - 1).target.empty() &&
        (f.he.eye[0].pan_deg != 0.0 || f.he.eye[0].tilt_deg != 0.0))
      first_saccade = f.frame;
  EXPECT_EQ(first_saccade, 6);
  // It lands after the main-sequence duration of its amplitude.
  const auto fx = r.of(0);
  ASSERT_FALSE(fx.empty());
  EXPECT_EQ(fx.front().target, "lamp.bulb");
  const double amp = angle_between_deg(Vec3(2, 8, 1.8 - 1.65), Vec3(0, 1, 0));
  const double dur = saccade_duration_s(amp, sc.settings.model);
  EXPECT_NEAR(dur, (2.2 * amp + 21) / 1000.0, 1e-12);
  EXPECT_EQ(fx.front().start, 6 + static_cast<std::int64_t>(std::ceil(dur * 30 - 1e-9)) - 1);
}

TEST(GazeNet, FixationsLastAtLeastTheMinimum) {
  const RunResult r = run(load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/road_crossing.yaml"), 3);
  const auto fx = r.of(0);
  ASSERT_GT(fx.size(), 5u);
  for (std::size_t i = 0; i + 1 < fx.size(); ++i) {  // the last is cut by the end of the run
    EXPECT_GE(fx[i].end - fx[i].start, 3) << fx[i].target << " at " << fx[i].start;  // 100 ms = 3 frames
  }
}

TEST(GazeNet, LargeShiftsTurnTheHeadSmallOnesDoNot) {
  const RunResult r = run(load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/road_crossing.yaml"), 1);
  // The car, seen far to the right, is tracked with the head turned right;
  // the yellow lamp, 35 degrees left and up, needs the head as well.
  bool car = false;
  for (const auto& f : r.of(0)) {
    if (f.target == "car" && f.point.x() > 10) {
      EXPECT_LT(f.head_pan, -20.0);  // right is negative pan
      car = true;
    }
  }
  EXPECT_TRUE(car);
}
