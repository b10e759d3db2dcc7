#include "sim/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ava {
namespace {

constexpr double kTol = 1e-9;

PlacedShape shape(Shape sh, Vec3 size, Vec3 pos, double yaw = 0.0) { return {sh, size, pos, yaw}; }

std::vector<Vec2> unit_square() { return {{0, 0}, {1, 0}, {1, 1}, {0, 1}}; }

double signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return 0.5 * a;
}

TEST(Geometry, PlacedCopiesTheFigureAtAPosition) {
  Figure f;
  f.shape = Shape::Cylinder;
  f.size = {0.3, 0.3, 1.2};
  f.position = {9, 9, 9};
  f.yaw_deg = 30.0;
  const PlacedShape s = placed(f, {1, 2, 0});
  EXPECT_EQ(s.shape, Shape::Cylinder);
  EXPECT_EQ(s.size, f.size);
  EXPECT_EQ(s.position, Vec3(1, 2, 0));
  EXPECT_EQ(s.yaw_deg, 30.0);
}

TEST(Geometry, ToWorldRotatesThenTranslates) {
  const PlacedShape s = shape(Shape::Box, {1, 1, 1}, {10, 20, 1}, 90.0);
  const Vec3 w = to_world(s, {1, 0, 0.5});  // local +x turns to world +y
  EXPECT_NEAR(w.x(), 10.0, kTol);
  EXPECT_NEAR(w.y(), 21.0, kTol);
  EXPECT_NEAR(w.z(), 1.5, kTol);
}

TEST(Geometry, CentreOfMassAndBoundingRadius) {
  EXPECT_TRUE(centre_of_mass(shape(Shape::Box, {2, 4, 3}, {1, 1, 0})).isApprox(Vec3(1, 1, 1.5)));
  EXPECT_TRUE(centre_of_mass(shape(Shape::Cylinder, {0.5, 0.5, 2}, {0, 0, 1})).isApprox(Vec3(0, 0, 2)));
  EXPECT_TRUE(centre_of_mass(shape(Shape::Mesh, {1, 1, 4}, {0, 0, 0})).isApprox(Vec3(0, 0, 2)));
  EXPECT_TRUE(centre_of_mass(shape(Shape::Sphere, {1, 1, 1}, {0, 0, 5})).isApprox(Vec3(0, 0, 5)));
  EXPECT_TRUE(centre_of_mass(shape(Shape::Plane, {4, 2, 1}, {0, 0, 1})).isApprox(Vec3(0, 0, 1)));

  EXPECT_NEAR(bounding_radius(shape(Shape::Box, {2, 4, 4}, Vec3::Zero())), 3.0, kTol);  // half of sqrt(4+16+16)
  EXPECT_NEAR(bounding_radius(shape(Shape::Sphere, {1.5, 0, 0}, Vec3::Zero())), 1.5, kTol);
  EXPECT_NEAR(bounding_radius(shape(Shape::Cylinder, {3, 3, 8}, Vec3::Zero())), 5.0, kTol);  // hypot(3, 4)
  EXPECT_NEAR(bounding_radius(shape(Shape::Plane, {6, 8, 1}, Vec3::Zero())), 5.0, kTol);
}

TEST(Geometry, RayHitsAxisAlignedBox) {
  const PlacedShape box = shape(Shape::Box, {2, 4, 3}, {1, 2, 0});  // x [0,2], y [0,4], z [0,3]
  auto t = ray_hit(box, {-5, 2, 1}, {1, 0, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 5.0, kTol);
  t = ray_hit(box, {1, 2, 10}, {0, 0, -1});  // onto the top face
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 7.0, kTol);
  EXPECT_FALSE(ray_hit(box, {-5, 2, 3.5}, {1, 0, 0}));   // passes above
  EXPECT_FALSE(ray_hit(box, {-5, 2, 1}, {-1, 0, 0}));    // points away
  EXPECT_FALSE(ray_hit(box, {-5, 2, 1}, {1, 0, 0}, 1e-6, 4.0));  // beyond t_max
}

TEST(Geometry, RayFromInsideBoxHitsTheExitFace) {
  const PlacedShape box = shape(Shape::Box, {2, 2, 2}, {0, 0, 0});
  const auto t = ray_hit(box, {0, 0, 1}, {0, 1, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, kTol);
}

TEST(Geometry, DiagonalRayEntersBoxThroughItsBase) {
  const PlacedShape box = shape(Shape::Box, {1, 1, 1}, {0, 0, 0});  // z [0,1]
  const Vec3 d = Vec3(1, 1, 1).normalized();
  const auto t = ray_hit(box, {-1, -1, -1}, d);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, std::sqrt(3.0), kTol);  // enters at the base centre (0, 0, 0)
}

TEST(Geometry, RayHitsRotatedBox) {
  // 2 x 4 turned by 90 degrees spans x [-2, 2], y [-1, 1].
  const PlacedShape box = shape(Shape::Box, {2, 4, 1}, {0, 0, 0}, 90.0);
  auto t = ray_hit(box, {-10, 0, 0.5}, {1, 0, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 8.0, kTol);
  t = ray_hit(box, {0, -10, 0.5}, {0, 1, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 9.0, kTol);
  EXPECT_TRUE(ray_hit(box, {1.5, -10, 0.5}, {0, 1, 0}));
  EXPECT_FALSE(ray_hit(box, {-10, 1.5, 0.5}, {1, 0, 0}));  // would hit if unrotated

  // A unit square turned 45 degrees meets the x axis at its corner, x = -sqrt(2)/2.
  const PlacedShape diamond = shape(Shape::Box, {1, 1, 1}, {0, 0, 0}, 45.0);
  t = ray_hit(diamond, {-10, 0, 0.5}, {1, 0, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 10.0 - std::sqrt(0.5), kTol);
  EXPECT_FALSE(ray_hit(diamond, {-10, 0.72, 0.5}, {1, 0, 0}));  // just beyond the top corner
}

TEST(Geometry, RayHitsSphere) {
  const PlacedShape s = shape(Shape::Sphere, {1, 1, 1}, {0, 0, 5});
  auto t = ray_hit(s, {0, -10, 5}, {0, 1, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 9.0, kTol);
  t = ray_hit(s, {0, -10, 5.6}, {0, 1, 0});  // chord at height 0.6: y = -0.8
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 9.2, kTol);
  EXPECT_FALSE(ray_hit(s, {0, -10, 6.1}, {0, 1, 0}));
  t = ray_hit(s, {0, 0, 5}, {0, 0, 1});  // from the centre: the surface above
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, kTol);
}

TEST(Geometry, RayHitsCappedCylinder) {
  const PlacedShape c = shape(Shape::Cylinder, {0.5, 0.5, 2}, {3, 0, 0});  // z [0, 2]
  auto t = ray_hit(c, {0, 0, 1}, {1, 0, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.5, kTol);
  t = ray_hit(c, {3.2, 0.1, 10}, {0, 0, -1});  // top cap
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 8.0, kTol);
  t = ray_hit(c, {3.2, 0, -1}, {0, 0, 1});  // bottom cap from below
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, kTol);
  // Slanted ray through the rim: side at x = 2.5 would be at z = 2.5, so it
  // enters through the top cap at z = 2, x = 3.
  const Vec3 d = Vec3(1, 0, -1).normalized();
  t = ray_hit(c, {0, 0, 5}, d);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 3.0 * std::sqrt(2.0), kTol);
  EXPECT_FALSE(ray_hit(c, {0, 0, 2.5}, {1, 0, 0}));     // above the top
  EXPECT_FALSE(ray_hit(c, {0, 0.6, 1}, {1, 0, 0}));     // beside it
  EXPECT_FALSE(ray_hit(c, {3.6, 0, 10}, {0, 0, -1}));   // outside the cap
}

TEST(Geometry, RayHitsPlaneFromAboveAndBelow) {
  const PlacedShape p = shape(Shape::Plane, {4, 2, 1}, {0, 0, 1});  // x [-2,2], y [-1,1], z = 1
  auto t = ray_hit(p, {0.5, 0.5, 3}, {0, 0, -1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0, kTol);
  t = ray_hit(p, {0.5, 0.5, -1}, {0, 0, 1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0, kTol);
  const Vec3 d = Vec3(1, 0, -1).normalized();
  t = ray_hit(p, {-1, 0, 2}, d);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, std::sqrt(2.0), kTol);
  EXPECT_FALSE(ray_hit(p, {0, 1.5, 3}, {0, 0, -1}));  // outside the rectangle
  EXPECT_FALSE(ray_hit(p, {-5, 0, 1}, {1, 0, 0}));    // in the plane: parallel
  EXPECT_FALSE(ray_hit(p, {0, 0, 3}, {0, 0, 1}));     // pointing away

  const PlacedShape turned = shape(Shape::Plane, {4, 2, 1}, {0, 0, 1}, 90.0);  // x [-1,1], y [-2,2]
  EXPECT_FALSE(ray_hit(turned, {1.5, 0, 3}, {0, 0, -1}));
  EXPECT_TRUE(ray_hit(turned, {0, 1.5, 3}, {0, 0, -1}));
}

TEST(Geometry, FootprintOfRotatedBox) {
  const auto f = footprint(shape(Shape::Box, {2, 1, 1}, {1, 1, 0}, 90.0));
  const std::vector<Vec2> want{{1.5, 0}, {1.5, 2}, {0.5, 2}, {0.5, 0}};
  ASSERT_EQ(f.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(f[i].x(), want[i].x(), kTol) << i;
    EXPECT_NEAR(f[i].y(), want[i].y(), kTol) << i;
  }
  EXPECT_NEAR(signed_area(f), 2.0, kTol);  // counter-clockwise
}

TEST(Geometry, FootprintOfPlaneAndMeshAreRectangles) {
  EXPECT_NEAR(signed_area(footprint(shape(Shape::Plane, {4, 2, 1}, {0, 0, 3}))), 8.0, kTol);
  EXPECT_NEAR(signed_area(footprint(shape(Shape::Mesh, {3, 2, 1}, {5, 5, 0}, 30.0))), 6.0, kTol);
}

TEST(Geometry, RoundFootprintsContainTheirDisc) {
  for (Shape sh : {Shape::Sphere, Shape::Cylinder}) {
    const auto f = footprint(shape(sh, {0.5, 0.5, 1}, {2, -1, 0}));
    ASSERT_EQ(f.size(), 16u);
    EXPECT_GT(signed_area(f), 0.0);
    // Edges are tangent to the circle of radius 0.5, at angles (k + 1/2) 22.5 deg.
    const double a = std::numbers::pi / 16;
    EXPECT_NEAR(distance_to_polygon(f, {2 + 0.8 * std::cos(a), -1 + 0.8 * std::sin(a)}), 0.3, kTol);
    EXPECT_TRUE(inside_polygon(f, {2.49, -1}));
    EXPECT_TRUE(inside_polygon(f, {2 + 0.49 * std::cos(0.2), -1 + 0.49 * std::sin(0.2)}));
  }
}

TEST(Geometry, InsidePolygonEvenOdd) {
  const auto sq = unit_square();
  EXPECT_TRUE(inside_polygon(sq, {0.5, 0.5}));
  EXPECT_FALSE(inside_polygon(sq, {1.5, 0.5}));
  EXPECT_FALSE(inside_polygon(sq, {0.5, -0.1}));
  // Concave L (clockwise on purpose): the notch is outside.
  const std::vector<Vec2> ell{{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
  EXPECT_TRUE(inside_polygon(ell, {0.5, 1.5}));
  EXPECT_TRUE(inside_polygon(ell, {1.5, 0.5}));
  EXPECT_FALSE(inside_polygon(ell, {1.5, 1.5}));
  EXPECT_FALSE(inside_polygon(std::vector<Vec2>{{0, 0}, {1, 1}}, {0.5, 0.5}));
}

TEST(Geometry, DistanceToPolygon) {
  const auto sq = unit_square();
  EXPECT_EQ(distance_to_polygon(sq, {0.5, 0.5}), 0.0);
  EXPECT_NEAR(distance_to_polygon(sq, {1.5, 0.5}), 0.5, kTol);  // to an edge
  EXPECT_NEAR(distance_to_polygon(sq, {-3, 0.2}), 3.0, kTol);
  EXPECT_NEAR(distance_to_polygon(sq, {4, 5}), 5.0, kTol);      // to the corner (1, 1)
}

TEST(Geometry, SegmentHitsPolygon) {
  const auto sq = unit_square();
  EXPECT_TRUE(segment_hits_polygon(sq, {-1, 0.5}, {2, 0.5}, 0.0));   // crosses
  EXPECT_TRUE(segment_hits_polygon(sq, {0.2, 0.2}, {0.8, 0.8}, 0.0));  // inside
  EXPECT_TRUE(segment_hits_polygon(sq, {0.5, 0.5}, {5, 5}, 0.0));    // leaves
  EXPECT_TRUE(segment_hits_polygon(sq, {1.5, 0.5}, {0.5, 1.5}, 0.0));  // touches corner (1, 1)

  // Passing 0.5 above the top edge.
  EXPECT_FALSE(segment_hits_polygon(sq, {-1, 1.5}, {2, 1.5}, 0.0));
  EXPECT_FALSE(segment_hits_polygon(sq, {-1, 1.5}, {2, 1.5}, 0.49));
  EXPECT_TRUE(segment_hits_polygon(sq, {-1, 1.5}, {2, 1.5}, 0.5));

  // Cutting past the corner (1, 1) along x + y = 2.2: distance 0.2 / sqrt(2).
  const double dc = 0.2 / std::sqrt(2.0);
  EXPECT_FALSE(segment_hits_polygon(sq, {1.7, 0.5}, {0.5, 1.7}, dc - 1e-6));
  EXPECT_TRUE(segment_hits_polygon(sq, {1.7, 0.5}, {0.5, 1.7}, dc + 1e-6));

  // Nearest point is the segment's end, 1 m from the right edge.
  EXPECT_FALSE(segment_hits_polygon(sq, {3, 0.5}, {2, 0.5}, 0.99));
  EXPECT_TRUE(segment_hits_polygon(sq, {3, 0.5}, {2, 0.5}, 1.0));
  EXPECT_FALSE(segment_hits_polygon(std::vector<Vec2>{}, {0, 0}, {1, 1}, 1.0));
}

}  // namespace
}  // namespace ava
