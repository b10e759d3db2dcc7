// The seed's worked example (4.3, Figs. 4.8-4.15) end to end: the sequence of
// list states and glances the figure captions describe.
#include <gtest/gtest.h>

#include "run_fixture.hpp"

using namespace ava;
using namespace ava::testing;

namespace {

const Scenario& road_crossing() {
  static const Scenario sc = load_scenario(std::string(AVA_SOURCE_DIR) + "/scenarios/road_crossing.yaml");
  return sc;
}

/// The beats of Figs. 4.8-4.15, each checked in order of time.
struct Story {
  bool light_first = false;          ///< Fig. 4.8: the yellow lamp posted and looked at first
  bool road_and_table_listed = false;///< Fig. 4.9: road.right and table on IntentionList, car on PList
  std::int64_t road = -1, car = -1, table = -1, monitor_again = -1, spontaneous = -1, ball = -1;
  std::int64_t ball_seen = -1;  ///< first fixation on the ball once it flies (frame 206 on), by any net
};

Story tell(const RunResult& r) {
  Story s;
  auto fx = r.of(0);
  // Before the first saccade the eyes are on their initial line of sight (target none).
  if (!fx.empty() && fx.front().source == "none") fx.erase(fx.begin());
  // Fig. 4.8 (frame 6 in the seed's fixed timing): the lamp is looked at first, heading
  // IntentionList while it is. The car joins PList by Fig. 4.9 (below): with the express
  // saccade of issue 10 the eyes reach the lamp by about 0.2 s, which leaves the car, 115
  // degrees to the right, outside the field of view until the eyes come back.
  s.light_first = false;
  if (!fx.empty() && fx.front().target == "traffic_light.yellow")
    for (std::int64_t k = fx.front().start; k < fx.front().end && !s.light_first; ++k)
      s.light_first = contains(r.at(k).intention, "traffic_light.yellow");
  for (const auto& f : r.frames) {
    if (f.frame <= 40 && contains(f.intention, "road.right") && contains(f.intention, "table") &&
        contains(f.plist, "car"))
      s.road_and_table_listed = true;
  }
  for (const auto& f : fx) {
    if (s.road < 0 && f.target == "road.right") s.road = f.start;

    if (s.table < 0 && f.target == "table" && f.source == "LocomotionNet") s.table = f.start;
  }
  // Fig. 4.10: the car tracked for 0.3 s or more: one glance of consecutive fixations on it
  // (catch-up saccades split a pursuit into fixations on the same target).
  for (std::size_t i = 0; i < fx.size() && s.car < 0; ++i) {
    if (fx[i].target != "car" || fx[i].level != "exogenous") continue;
    std::size_t j = i;
    while (j + 1 < fx.size() && fx[j + 1].target == "car") ++j;
    if (fx[j].end - fx[i].start >= 9) s.car = fx[i].start;
    i = j;
  }
  for (const auto& f : fx) {
    // A monitored site glanced at again after the first round (Figs. 4.12, 4.13).
    if (s.monitor_again < 0 && f.source == "MonitorNet" && f.start > std::max(s.road, s.table)) s.monitor_again = f.start;
  }
  for (const auto& f : r.frames) {
    // Fig. 4.14: both lists empty after the crossing.
    if (s.spontaneous < 0 && f.frame > std::max({s.monitor_again, s.road, s.table}) && f.spontaneous && f.intention.empty() && f.plist.empty())
      s.spontaneous = f.frame;
  }
  for (const auto& f : fx) {
    if (s.ball < 0 && f.target == "ball" && f.level == "exogenous" && f.source == "MotionSensor") s.ball = f.start;
    // The flying ball is also the most conspicuous thing in view: where spontaneous
    // looking reaches it before the motion sensor's 0.15 s are up, it is tracked all the same.
    if (s.ball_seen < 0 && f.target == "ball" && f.start >= 206) s.ball_seen = f.start;
  }
  return s;
}

}  // namespace

TEST(RoadCrossing, DefaultSeedFollowsTheSeedsSequence) {
  const RunResult r = run(road_crossing(), road_crossing().settings.seed);
  const Story s = tell(r);
  EXPECT_TRUE(s.light_first);
  EXPECT_TRUE(s.road_and_table_listed);
  EXPECT_GE(s.road, 0);
  EXPECT_GE(s.car, 0);
  EXPECT_GE(s.table, 0);
  EXPECT_LT(s.car, 120) << "the car is tracked while Stanley crosses";
  // Seed 1 pursues the car (distracted, D = 0.4) through the second monitoring round, so
  // Figs. 4.12-4.13 are held over seeds below; the lapse into spontaneous looking is not.
  EXPECT_GT(s.spontaneous, std::max(s.road, s.table));
  EXPECT_LT(s.spontaneous, 211);
  // Fig. 4.15: the ball reaches PList near frame 211 and is tracked.
  std::int64_t ball_listed = -1;
  for (const auto& f : r.frames)
    if (ball_listed < 0 && contains(f.plist, "ball")) ball_listed = f.frame;
  EXPECT_NEAR(static_cast<double>(ball_listed), 211.0, 6.0);
  EXPECT_GE(s.ball, ball_listed);
  EXPECT_LT(s.ball, 250);
  // 12 s at 30 Hz: "approximately 360 frames" (seed 4.3.1).
  EXPECT_EQ(r.final_state.frame, 360);
}

TEST(RoadCrossing, TheStoryHoldsOverSeeds) {
  // Distractibility makes runs differ; the beats of the story must not.
  int light = 0, listed = 0, car = 0, again = 0, ball = 0, spont = 0;
  constexpr int kSeeds = 40;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const Story s = tell(run(road_crossing(), seed));
    light += s.light_first;
    listed += s.road_and_table_listed;
    car += s.car >= 0 && s.car < 150;
    again += s.monitor_again > 0;
    ball += s.ball_seen >= 206 && s.ball_seen < 260;
    spont += s.spontaneous > 0 && s.spontaneous < 211;
  }
  EXPECT_EQ(light, kSeeds);
  EXPECT_GE(listed, kSeeds * 9 / 10);
  EXPECT_GE(car, kSeeds * 8 / 10);
  EXPECT_GE(again, kSeeds * 8 / 10);  // Figs. 4.12-4.13: the monitored sites glanced at again
  EXPECT_GE(ball, kSeeds * 9 / 10);
  EXPECT_GE(spont, kSeeds * 9 / 10);
}
