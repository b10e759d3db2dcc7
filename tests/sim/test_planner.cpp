#include "sim/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/geometry.hpp"

namespace ava {
namespace {

using Polys = std::vector<std::vector<Vec2>>;

std::vector<Vec2> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

double path_length(const Vec2& start, const std::vector<Vec2>& path) {
  double l = 0.0;
  Vec2 p = start;
  for (const Vec2& w : path) l += (w - p).norm(), p = w;
  return l;
}

// Every leg keeps at least `c` from every obstacle.
void expect_clear(const Vec2& start, const std::vector<Vec2>& path, const Polys& obs, double c) {
  Vec2 p = start;
  for (const Vec2& w : path) {
    for (const auto& o : obs) EXPECT_FALSE(segment_hits_polygon(o, p, w, c)) << p.transpose() << " -> " << w.transpose();
    p = w;
  }
}

PlanQuery query(const Vec2& s, const Vec2& g, const Polys& obs, double c = 0.25) {
  PlanQuery q;
  q.start = s;
  q.goal = g;
  q.obstacles = obs;
  q.clearance_m = c;
  return q;
}

TEST(Planner, ClearStraightLineIsJustTheGoal) {
  const Polys obs{rect(2, 2, 3, 3)};
  const auto p = plan_path(query({0, 0}, {5, 0}, obs));
  ASSERT_TRUE(p);
  ASSERT_EQ(p->size(), 1u);
  EXPECT_EQ(p->front(), Vec2(5, 0));
  EXPECT_TRUE(plan_path(query({0, 0}, {5, 0}, {})));
}

TEST(Planner, GoesAroundAWallByTheShorterEnd) {
  // Wall x [-0.1, 0.1], y [-3, 1]: the top end is nearer. Nodes are the wall's
  // corners pushed out by 1.01 clearance along both axes.
  const double c = 0.25, m = 1.01 * c;
  const Polys obs{rect(-0.1, -3, 0.1, 1)};
  const auto p = plan_path(query({-3, 0}, {3, 0}, obs, c));
  ASSERT_TRUE(p);
  ASSERT_EQ(p->size(), 3u);
  EXPECT_NEAR((*p)[0].x(), -0.1 - m, 1e-12);
  EXPECT_NEAR((*p)[0].y(), 1 + m, 1e-12);
  EXPECT_NEAR((*p)[1].x(), 0.1 + m, 1e-12);
  EXPECT_NEAR((*p)[1].y(), 1 + m, 1e-12);
  EXPECT_EQ((*p)[2], Vec2(3, 0));
  const double want = 2 * std::hypot(3 - (0.1 + m), 1 + m) + 2 * (0.1 + m);
  EXPECT_NEAR(path_length({-3, 0}, *p), want, 1e-9);
  expect_clear({-3, 0}, *p, obs, c);
}

TEST(Planner, SymmetricWallHasTheKnownLength) {
  const double c = 0.25, m = 1.01 * c;
  const Polys obs{rect(-0.1, -2, 0.1, 2)};
  const auto p = plan_path(query({-3, 0}, {3, 0}, obs, c));
  ASSERT_TRUE(p);
  EXPECT_NEAR(path_length({-3, 0}, *p), 2 * std::hypot(3 - (0.1 + m), 2 + m) + 2 * (0.1 + m), 1e-9);
  expect_clear({-3, 0}, *p, obs, c);
}

TEST(Planner, WeavesThroughSeveralObstacles) {
  PlacedShape pillar;
  pillar.shape = Shape::Cylinder;
  pillar.size = {0.4, 0.4, 2};
  pillar.position = {2, 0.3, 0};
  const Polys obs{rect(-0.1, -2, 0.1, 2), footprint(pillar), rect(4, -1, 4.5, 3)};
  const Vec2 s{-3, 0}, g{7, 0};
  const auto p = plan_path(query(s, g, obs));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->back(), g);
  EXPECT_GT(path_length(s, *p), (g - s).norm());
  expect_clear(s, *p, obs, 0.25);
}

TEST(Planner, GoalInsideOrTooCloseToAnObstacle) {
  const Polys obs{rect(-0.1, -2, 0.1, 2)};
  EXPECT_FALSE(plan_path(query({-3, 0}, {0, 0}, obs)));     // inside
  EXPECT_FALSE(plan_path(query({-3, 0}, {0.2, 0}, obs)));   // 0.1 m from it, clearance 0.25
  EXPECT_TRUE(plan_path(query({-3, 0}, {0.4, 0}, obs)));
}

TEST(Planner, GoalWalledOffByARing) {
  // Four overlapping walls around (0, 0).
  const Polys ring{rect(-2, -2, 2, -1.8), rect(1.8, -2, 2, 2), rect(-2, 1.8, 2, 2), rect(-2, -2, -1.8, 2)};
  EXPECT_FALSE(plan_path(query({5, 0}, {0, 0}, ring)));
  EXPECT_FALSE(plan_path(query({0, 0}, {5, 0}, ring)));  // and the way out

  // A 0.4 m gap is narrower than the 0.5 m body: still closed; a 1 m gap lets it out.
  const Polys narrow{rect(-2, -2, 2, -1.8), rect(1.8, -2, 2, -0.2), rect(1.8, 0.2, 2, 2), rect(-2, 1.8, 2, 2),
                     rect(-2, -2, -1.8, 2)};
  EXPECT_FALSE(plan_path(query({5, 0}, {0, 0}, narrow)));
  const Polys wide{rect(-2, -2, 2, -1.8), rect(1.8, -2, 2, -0.5), rect(1.8, 0.5, 2, 2), rect(-2, 1.8, 2, 2),
                   rect(-2, -2, -1.8, 2)};
  const auto p = plan_path(query({5, 3}, {0, 0}, wide));
  ASSERT_TRUE(p);
  expect_clear({5, 3}, *p, wide, 0.25);
}

TEST(Planner, RespectsBounds) {
  const double c = 0.25, m = 1.01 * c;
  const Polys obs{rect(-0.1, -3, 0.1, 1)};
  PlanQuery q = query({-3, 0}, {3, 0}, obs, c);
  q.bounds = std::pair{Vec2(-5, -5), Vec2(5, 1.2)};  // the short way round is outside
  const auto p = plan_path(q);
  ASSERT_TRUE(p);
  for (const Vec2& w : *p) EXPECT_LE(w.y(), 1.2);
  EXPECT_NEAR(path_length(q.start, *p), 2 * std::hypot(3 - (0.1 + m), 3 + m) + 2 * (0.1 + m), 1e-9);
  expect_clear(q.start, *p, obs, c);

  q.bounds = std::pair{Vec2(-5, -3), Vec2(5, 1.2)};  // both ways out of bounds
  EXPECT_FALSE(plan_path(q));
  q.bounds = std::pair{Vec2(-5, -5), Vec2(2, 5)};    // goal outside
  EXPECT_FALSE(plan_path(q));
  q.bounds = std::pair{Vec2(-2, -5), Vec2(5, 5)};    // start outside
  EXPECT_FALSE(plan_path(q));
}

TEST(Planner, StartWithinClearanceMayLeave) {
  const Polys obs{rect(-0.1, -2, 0.1, 2)};
  // 0.1 m from the wall: walking straight away is allowed.
  auto p = plan_path(query({-0.2, 0}, {-3, 0}, obs));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->size(), 1u);
  // To the far side: around the wall, never closer than where it started.
  p = plan_path(query({-0.2, 0}, {3, 0}, obs));
  ASSERT_TRUE(p);
  ASSERT_GE(p->size(), 2u);
  EXPECT_FALSE(segment_hits_polygon(obs[0], {-0.2, 0}, p->front(), 0.099));
  expect_clear(p->front(), std::vector<Vec2>(p->begin() + 1, p->end()), obs, 0.25);
}

TEST(Planner, ZeroClearanceStillGoesAround) {
  const Polys obs{rect(-0.1, -2, 0.1, 2)};
  const auto p = plan_path(query({-3, 0}, {3, 0}, obs, 0.0));
  ASSERT_TRUE(p);
  EXPECT_NEAR(path_length({-3, 0}, *p), 2 * std::hypot(2.9, 2) + 0.2, 1e-5);
  expect_clear({-3, 0}, *p, obs, 0.0);
  EXPECT_FALSE(plan_path(query({-3, 0}, {0, 0}, obs, 0.0)));  // goal inside
}

TEST(Planner, StartInsideAnObstacleMayLeave) {
  const Polys obs{rect(-0.1, -2, 0.1, 2), rect(-5, -5, -4, 5)};
  const auto p = plan_path(query({0, 0}, {-2, 0}, obs));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->back(), Vec2(-2, 0));
}

TEST(Planner, IsDeterministic) {
  const Polys obs{rect(-0.1, -2, 0.1, 2), rect(1, -0.5, 1.5, 0.5)};
  const auto a = plan_path(query({-3, 0}, {3, 0}, obs));
  const auto b = plan_path(query({-3, 0}, {3, 0}, obs));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); ++i) EXPECT_EQ((*a)[i], (*b)[i]);
}

}  // namespace
}  // namespace ava
