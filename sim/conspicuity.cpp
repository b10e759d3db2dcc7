#include "sim/conspicuity.hpp"

#include <algorithm>
#include <cmath>

#include "sim/color.hpp"
#include "sim/geometry.hpp"
#include "sim/world.hpp"

namespace ava {

ObjectContrastFieldOfView::ObjectContrastFieldOfView(const Scenario& sc) { seen_.reserve(sc.figures.size()); }

int ObjectContrastFieldOfView::conspicuous(const Scenario& sc, const SimState& st, const ViewRequest& view,
                                           std::span<CandidatePoint> out) {
  seen_.clear();
  const int self = view.agent >= 0 ? sc.agents[view.agent].figure : -1;
  const PanTilt g = pan_tilt_of(view.gaze);
  for (std::size_t i = 0; i < sc.figures.size(); ++i) {
    const int f = static_cast<int>(i);
    if (f == self) continue;
    if (sc.figures[i].shape == Shape::Plane) continue;  // floors are the surround, not objects
    const Vec3 c = st.figures[i].centre;
    const Vec3 rel = c - view.eye;
    const double dist = rel.norm();
    if (dist < 1e-6) continue;
    const PanTilt t = pan_tilt_of(rel);
    if (std::abs(wrap_deg(t.pan_deg - g.pan_deg)) > view.h_fov_deg / 2 ||
        std::abs(t.tilt_deg - g.tilt_deg) > view.v_fov_deg / 2)
      continue;
    const Vec3 dir = rel / dist;
    // Visible when the ray to its centre meets it first.
    const double r = st.figures[i].radius;
    const int hit = first_hit(sc, st, view.eye, dir, dist + r, self);
    if (hit != f) continue;
    const double ar = std::atan2(r, dist);
    seen_.push_back({f, c, dist, deg(ar), dir, std::cos(ar), std::sin(ar)});
  }
  // Contrast of each against the mean colour of its neighbourhood: other
  // figures within three of its angular radii plus 5 deg, weighted by angular
  // area, and the background (sky above the horizon, ground below) for the rest.
  const ColorSpace space = sc.settings.conspicuity_space;
  const int k = static_cast<int>(out.size());
  int n = 0;
  for (const Seen& s : seen_) {
    const double hood = 3.0 * s.radius_deg + 5.0;
    const double hood_area = hood * hood;
    const double ch = std::cos(hood * kRadPerDeg), sh = std::sin(hood * kRadPerDeg);
    double wr = 0, wg = 0, wb = 0, wsum = 0;
    for (const Seen& o : seen_) {
      if (o.figure == s.figure) continue;
      // Within the neighbourhood when the separation is below hood + o's radius:
      // compared as cosines, cos(a + b) = cos a cos b - sin a sin b.
      if (s.dir.dot(o.dir) < ch * o.cos_r - sh * o.sin_r) continue;
      const double w = std::min(o.radius_deg * o.radius_deg, hood_area);
      const Color& oc = sc.figures[o.figure].color;
      wr += w * oc.r;
      wg += w * oc.g;
      wb += w * oc.b;
      wsum += w;
    }
    const double bg = std::max(0.0, hood_area - wsum);
    const Color& back = s.dir.z() >= 0.0 ? sc.settings.sky : sc.settings.ground;
    wr += bg * back.r;
    wg += bg * back.g;
    wb += bg * back.b;
    wsum += bg;
    const Color surround{wr / wsum, wg / wsum, wb / wsum};
    const double contrast = color_distance(sc.figures[s.figure].color, surround, space);
    // A small size term so that a speck does not outrank a plainly visible object.
    const double score = contrast * std::sqrt(std::min(1.0, s.radius_deg / 2.0));
    // Keep the k best, sorted (insertion; k is small). Ties: lower figure index first.
    int pos = n;
    while (pos > 0 && out[pos - 1].score < score) --pos;
    if (pos >= k) continue;
    for (int j = std::min(n, k - 1); j > pos; --j) out[j] = out[j - 1];
    out[pos] = {s.centre, s.figure, score, true};
    if (n < k) ++n;
  }
  return n;
}

}  // namespace ava
