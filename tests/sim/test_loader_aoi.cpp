// Scenario sections for the statistics: AOI groups, critical events, road_ahead.
#include <gtest/gtest.h>

#include "run_fixture.hpp"

using namespace ava;
using namespace ava::testing;

namespace {

std::string with(const std::string& tail) { return base_world("") + "requests: []\n" + tail; }

void expect_error(const std::string& yaml, int line, int column, const std::string& phrase) {
  try {
    load(yaml);
    FAIL() << "loaded: expected an error containing " << phrase;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

int line_of(const std::string& yaml, const std::string& needle) {
  const auto pos = yaml.find(needle);
  return 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + static_cast<long>(pos), '\n'));
}

}  // namespace

TEST(ScenarioAois, GroupsCriticalEventsAndRoadAhead) {
  const Scenario sc = load(with("aois:\n  lamp_area: [lamp, lamp.bulb, red_box]\n  all: [lamp_area, blue_box]\n"
                                "road_ahead: lamp_area\n"
                                "critical_events:\n  - {name: yellow, when: 'state(lamp) == \"yellow\"', look_at: lamp.bulb, "
                                "deadline: 0.5}\n"));
  ASSERT_EQ(sc.aois.size(), 2u);
  EXPECT_EQ(sc.aois[1].members, (std::vector<std::string>{"lamp_area", "blue_box"}));
  EXPECT_EQ(sc.road_ahead, "lamp_area");
  ASSERT_EQ(sc.critical_events.size(), 1u);
  EXPECT_EQ(sc.critical_events[0].agent, 0);
  EXPECT_DOUBLE_EQ(sc.critical_events[0].deadline_s, 0.5);
  EXPECT_EQ(sc.critical_events[0].look_at, (std::vector<std::string>{"lamp.bulb"}));
}

TEST(ScenarioAois, BadInputNamesTheSpot) {
  const std::string unknown = with("aois:\n  g: [lamp, lamb]\n");
  expect_error(unknown, line_of(unknown, "  g: [lamp, lamb]"), 13, "unknown area of interest \"lamb\"");
  const std::string clash = with("aois:\n  lamp: [red_box]\n");
  expect_error(clash, line_of(clash, "  lamp: [red_box]"), 3, "has the name of a figure");
  const std::string bad_when = with("critical_events:\n  - {name: e, when: 'distance(lamp, al) <', look_at: lamp}\n");
  expect_error(bad_when, line_of(bad_when, "  - {name: e"), 42, "bad condition");
  const std::string no_look = with("critical_events:\n  - {name: e, when: 'time > 1'}\n");
  expect_error(no_look, line_of(no_look, "  - {name: e"), 5, "look_at");
  const std::string bad_deadline = with("critical_events:\n  - {name: e, when: 'time > 1', look_at: lamp, deadline: -1}\n");
  expect_error(bad_deadline, line_of(bad_deadline, "  - {name: e"), 58, "deadline");
}
