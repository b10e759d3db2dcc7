#include "viz/osmesa_fov.hpp"

#include <stdexcept>

namespace ava::viz {

OsmesaFieldOfView::OsmesaFieldOfView(const Scenario& sc, SnapshotSink sink)
    : renderer_(sc, sc.settings.snapshot.width, sc.settings.snapshot.height),
      contrast_(sc.settings.snapshot.width, sc.settings.snapshot.height),
      settings_(ContrastSettings::from(sc.settings)),
      picks_(static_cast<std::size_t>(std::max(1, sc.settings.model.spontaneous_candidates))),
      sink_(std::move(sink)) {}

int OsmesaFieldOfView::conspicuous(const Scenario& sc, const SimState& st, const ViewRequest& view,
                                   std::span<CandidatePoint> out) {
  Camera cam;
  cam.eye = view.eye;
  cam.forward = view.gaze.normalized();
  cam.h_fov_deg = sc.settings.snapshot.h_fov_deg;
  cam.width = sc.settings.snapshot.width;
  cam.height = sc.settings.snapshot.height;
  const int self = view.agent >= 0 ? sc.agents[view.agent].figure : -1;
  renderer_.render(sc, st, cam, self, snap_);
  ++renders_;
  // A render that drew figures into view but left the colour buffer black is a
  // failure of the renderer, never data.
  bool any_figure = false, any_light = false;
  for (std::size_t i = 0; i < snap_.id.size() && !(any_figure && any_light); ++i) {
    if (snap_.id[i] >= 0) any_figure = true;
    const std::uint8_t* p = &snap_.rgba[4 * i];
    if (p[0] | p[1] | p[2]) any_light = true;
  }
  if (any_figure && !any_light) throw std::runtime_error("the snapshot came back black: OSMesa rendered nothing");
  contrast_.compute(snap_.rgba.data(), settings_);
  const std::size_t k = std::min(out.size(), picks_.size());
  const int n = contrast_.pick(snap_.id.data(), settings_, std::span<Pick>(picks_.data(), k));
  for (int i = 0; i < n; ++i) {
    const Pick& p = picks_[i];
    out[i] = CandidatePoint{renderer_.point_at(snap_, p.x, p.y), snap_.id_at(p.x, p.y), static_cast<double>(p.score), false};
  }
  if (sink_) sink_(view.agent, st.frame, snap_, contrast_, std::span<const Pick>(picks_.data(), n));
  return n;
}

}  // namespace ava::viz
