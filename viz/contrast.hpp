// The contrast pass of spontaneous looking (seed 4.2.5): per pixel, the colour
// distance to its neighbourhood, in RGB (as the seed does it) or CIE L*u*v*
// (its stated next step, perceptually uniform); then the k most conspicuous
// locations, spread apart by non-maximum suppression. Pure C++ on the
// snapshot's pixels: no GL.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "sim/scenario.hpp"

namespace ava::viz {

struct Snapshot;

struct ContrastSettings {
  ColorSpace space = ColorSpace::Luv;
  int radius_px = 4;        ///< surround: the (2r+1)^2 box around the pixel
  bool multiscale = false;  ///< centre-surround at r, 2r and 4r, averaged
  int spread_px = 40;       ///< chosen locations at least this far apart
  static ContrastSettings from(const Settings& s);
};

struct Pick {
  int x = 0, y = 0;     ///< pixel, y = 0 top row
  float score = 0.0f;   ///< conspicuity there
};

/// Works on blocks of `block` x `block` snapshot pixels (colours averaged), so
/// a 1000x400 snapshot is compared on a 500x200 grid by default; radii and the
/// spread are given in snapshot pixels.
class ContrastPass {
 public:
  ContrastPass(int width, int height, int block = 2);

  /// Conspicuity of `rgba` (width x height x 4, top row first).
  void compute(const std::uint8_t* rgba, const ContrastSettings& s);

  /// Up to out.size() most conspicuous locations, best first, at least
  /// spread_px apart, only where `id` (width x height, top row first) names a
  /// figure (>= 0) and the contrast is at least just noticeable (2.3). Picks
  /// are snapshot pixels. Returns how many (0 for a uniform view).
  int pick(const std::int32_t* id, const ContrastSettings& s, std::span<Pick> out);

  /// Conspicuity per grid cell (grid_width x grid_height).
  const std::vector<float>& map() const { return map_; }
  int width() const { return w_; }
  int height() const { return h_; }
  int grid_width() const { return gw_; }
  int grid_height() const { return gh_; }
  int block() const { return b_; }

 private:
  void box_mean(int r);
  int w_, h_, b_, gw_, gh_;
  std::vector<float> col_[3];       ///< working colour per grid cell, one plane per channel
  std::vector<float> tmp_[3], mean_[3];  ///< box filter scratch
  std::vector<float> colsum_;       ///< vertical running sums, one per column
  std::vector<float> map_;          ///< conspicuity per grid cell
  struct CacheEntry {
    std::uint32_t key = 0;          ///< rgb | 1 << 24 when filled
    float c[3] = {0, 0, 0};
  };
  std::vector<CacheEntry> cache_;   ///< colour conversions, direct-mapped
  ColorSpace cache_space_ = ColorSpace::Luv;  ///< the space cache_ holds
  std::vector<Pick> cells_;         ///< best pixel of each spread cell
};

}  // namespace ava::viz
