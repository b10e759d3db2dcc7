#include "sim/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/geometry.hpp"

namespace ava {
namespace {

// Graph nodes sit slightly outside the clearance band, and edges are checked
// slightly inside it, so that a path running along an inflated edge is allowed.
constexpr double kNodeInflate = 1.01;
constexpr double kEdgeSlack = 0.999;

double signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return 0.5 * a;
}

// Vertices of a convex polygon moved outward along their bisectors so that
// every edge moves out by `d` (a mitred offset).
void inflated_vertices(const std::vector<Vec2>& poly, double d, std::vector<Vec2>& out) {
  const std::size_t n = poly.size();
  if (n == 0) return;
  if (n < 3) {  // degenerate: a point or a segment; box it in
    Vec2 lo = poly[0], hi = poly[0];
    for (const Vec2& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    out.emplace_back(lo.x() - d, lo.y() - d);
    out.emplace_back(hi.x() + d, lo.y() - d);
    out.emplace_back(hi.x() + d, hi.y() + d);
    out.emplace_back(lo.x() - d, hi.y() + d);
    return;
  }
  const double orient = signed_area(poly) >= 0.0 ? 1.0 : -1.0;  // CCW +1
  auto normal = [&](const Vec2& a, const Vec2& b) -> std::optional<Vec2> {
    const Vec2 e = b - a;
    const double l = e.norm();
    if (l <= 0.0) return std::nullopt;
    return Vec2{e.y(), -e.x()} * (orient / l);  // outward for the polygon's orientation
  };
  for (std::size_t i = 0; i < n; ++i) {
    // Nearest distinct neighbours, so repeated vertices do not break the normals.
    std::size_t ip = (i + n - 1) % n, in = (i + 1) % n;
    while (ip != i && poly[ip] == poly[i]) ip = (ip + n - 1) % n;
    while (in != i && poly[in] == poly[i]) in = (in + 1) % n;
    if (ip == i || in == i) continue;
    const auto n1 = normal(poly[ip], poly[i]), n2 = normal(poly[i], poly[in]);
    if (!n1 || !n2) continue;
    const Vec2 s = *n1 + *n2;
    const double sl = s.norm();
    if (sl < 1e-9) continue;  // a 180-degree spike: no finite mitre
    const Vec2 b = s / sl;
    const double c = b.dot(*n1);  // cos of half the turn
    if (c < 1e-3) continue;
    out.push_back(poly[i] + b * (d / c));
  }
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

bool in_bounds(const PlanQuery& q, const Vec2& p) {
  if (!q.bounds) return true;
  const auto& [lo, hi] = *q.bounds;
  return p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y();
}

}  // namespace

std::optional<std::vector<Vec2>> plan_path(const PlanQuery& q) {
  const double c = std::max(0.0, q.clearance_m);
  const std::size_t m = q.obstacles.size();
  // Within clearance, or inside (which matters when the clearance is 0).
  auto too_close = [&](double d) { return d < c || d <= 0.0; };
  if (!in_bounds(q, q.start) || !in_bounds(q, q.goal)) return std::nullopt;
  for (const auto& o : q.obstacles)
    if (too_close(distance_to_polygon(o, q.goal))) return std::nullopt;

  // How close the start already is to each obstacle it stands within
  // clearance of: edges from the start may not get any closer (0: ignore it).
  std::vector<double> start_r(m, c * kEdgeSlack);
  std::vector<bool> start_near(m, false);
  for (std::size_t k = 0; k < m; ++k) {
    const double d0 = distance_to_polygon(q.obstacles[k], q.start);
    if (too_close(d0)) {
      start_near[k] = true;
      start_r[k] = d0 * kEdgeSlack;
    }
  }
  // Bounding circles: most segments pass far from most obstacles.
  std::vector<Vec2> centre(m, Vec2::Zero());
  std::vector<double> radius(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const auto& o = q.obstacles[k];
    for (const Vec2& v : o) centre[k] += v;
    if (!o.empty()) centre[k] /= static_cast<double>(o.size());
    for (const Vec2& v : o) radius[k] = std::max(radius[k], (v - centre[k]).norm());
  }
  auto clear = [&](const Vec2& a, const Vec2& b, bool from_start) {
    for (std::size_t k = 0; k < m; ++k) {
      if (point_segment_distance(centre[k], a, b) > radius[k] + c) continue;
      if (from_start && start_near[k]) {
        if (start_r[k] > 0.0 && segment_hits_polygon(q.obstacles[k], a, b, start_r[k])) return false;
        continue;
      }
      if (segment_hits_polygon(q.obstacles[k], a, b, c * kEdgeSlack)) return false;
    }
    return true;
  };
  if (clear(q.start, q.goal, true)) return std::vector<Vec2>{q.goal};

  // Nodes: 0 start, 1 goal, then usable inflated obstacle vertices.
  std::vector<Vec2> nodes{q.start, q.goal};
  std::vector<Vec2> verts;
  for (const auto& o : q.obstacles) {
    verts.clear();
    inflated_vertices(o, c > 0.0 ? c * kNodeInflate : 1e-6, verts);  // off the boundary even for c = 0
    for (const Vec2& v : verts) {
      if (!in_bounds(q, v)) continue;
      bool free = true;
      for (const auto& other : q.obstacles)
        if (too_close(distance_to_polygon(other, v))) { free = false; break; }
      if (free) nodes.push_back(v);
    }
  }

  // Dijkstra on the dense visibility graph; edges are tested when a node is
  // settled. Ties go to the lower node index, so the result is deterministic.
  const std::size_t n = nodes.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, kInf);
  std::vector<std::size_t> prev(n, n);
  std::vector<bool> done(n, false);
  dist[0] = 0.0;
  for (;;) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && dist[i] < kInf && (u == n || dist[i] < dist[u])) u = i;
    if (u == n) return std::nullopt;  // walled off
    if (u == 1) break;
    done[u] = true;
    for (std::size_t v = 1; v < n; ++v) {
      if (done[v]) continue;
      const double w = dist[u] + (nodes[v] - nodes[u]).norm();
      if (w >= dist[v]) continue;
      if (!clear(nodes[u], nodes[v], u == 0)) continue;
      dist[v] = w;
      prev[v] = u;
    }
  }
  std::vector<Vec2> path;
  for (std::size_t v = 1; v != 0; v = prev[v]) path.push_back(nodes[v]);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace ava
