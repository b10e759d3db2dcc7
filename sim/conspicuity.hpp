// The object-level conspicuity measure: the stand-in for the image-based
// contrast pass whenever no snapshot renderer is plugged in (FieldOfView,
// sim/field_of_view.hpp).
#pragma once
#include <span>

#include "sim/scenario.hpp"
#include "sim/state.hpp"

namespace ava {

/// Placeholder conspicuity: per visible figure, the colour distance (settings:
/// conspicuity space) between its colour and the angular-area-weighted mean
/// colour of everything within its neighbourhood (other figures and the sky or
/// ground background), times a small size term so that a speck does not win.
class ObjectContrastFieldOfView final : public FieldOfView {
 public:
  explicit ObjectContrastFieldOfView(const Scenario& sc);
  int conspicuous(const Scenario& sc, const SimState& st, const ViewRequest& view,
                  std::span<CandidatePoint> out) override;
  const char* name() const override { return "object-contrast"; }

 private:
  struct Seen {
    int figure;
    Vec3 centre;
    double dist;
    double radius_deg;  ///< angular radius
    Vec3 dir;
    double cos_r, sin_r;  ///< of the angular radius
    double pan_deg, tilt_deg;  ///< direction in the world
    double score;
    int cell;                  ///< angular grid cell
  };
  std::vector<Seen> seen_;        ///< scratch, capacity = figures
  std::vector<int> cell_start_;   ///< angular grid: first item of each cell (+ end)
  std::vector<int> cell_fill_;    ///< write cursor per cell
  std::vector<int> cell_items_;   ///< indices into seen_, grouped by cell
  std::vector<int> ranked_;       ///< best few by score, before the visibility test
};

}  // namespace ava
