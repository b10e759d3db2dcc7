// The field of view spontaneous looking asks for (sim/field_of_view.hpp),
// implemented with the OSMesa snapshot and the contrast pass: the seed's
// 1000x400 snapshot, its locally conspicuous pixels, and rays back into the
// scene through the id and depth buffers (seed 4.2.5, Fig. 4.4).
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "sim/field_of_view.hpp"
#include "viz/contrast.hpp"
#include "viz/snapshot.hpp"

namespace ava::viz {

/// Called after each snapshot with what it saw and chose (for --snapshots).
using SnapshotSink = std::function<void(int agent, std::int64_t frame, const Snapshot& snap,
                                        const ContrastPass& contrast, std::span<const Pick> picks)>;

class OsmesaFieldOfView final : public FieldOfView {
 public:
  /// Throws std::runtime_error when OSMesa is missing, MeshError for bad meshes.
  explicit OsmesaFieldOfView(const Scenario& sc, SnapshotSink sink = nullptr);
  int conspicuous(const Scenario& sc, const SimState& st, const ViewRequest& view,
                  std::span<CandidatePoint> out) override;
  const char* name() const override { return "osmesa-snapshot"; }

  const Snapshot& last_snapshot() const { return snap_; }
  const ContrastPass& contrast() const { return contrast_; }
  long long renders() const { return renders_; }

 private:
  SnapshotRenderer renderer_;
  ContrastPass contrast_;
  ContrastSettings settings_;
  Snapshot snap_;
  std::vector<Pick> picks_;
  SnapshotSink sink_;
  long long renders_ = 0;
};

}  // namespace ava::viz
