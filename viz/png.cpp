#include "viz/png.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "viz/contrast.hpp"
#include "viz/snapshot.hpp"

namespace ava::viz {

void write_png(const std::string& path, int width, int height, int channels, const std::uint8_t* pixels) {
  const std::string tmp = path + ".tmp.png";
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) throw std::runtime_error("cannot write PNG " + path + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  if (!out->open(tmp, spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels) || !out->close()) {
    const std::string err = out->geterror();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write PNG " + path + ": " + err);
  }
  std::filesystem::rename(tmp, path);
}

void write_snapshot_pngs(const std::string& stem, const Snapshot& snap, const ContrastPass& contrast,
                         std::span<const Pick> picks) {
  const int w = snap.width, h = snap.height;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);  // alpha holds ids, not colour
  for (std::size_t i = 0; i < rgb.size() / 3; ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = snap.rgba[4 * i + c];
  write_png(stem + "_view.png", w, h, 3, rgb.data());
  const auto& map = contrast.map();
  const float top = std::max(1e-6f, *std::max_element(map.begin(), map.end()));
  // Shown at the snapshot's size: each grid cell fills its block of pixels.
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h, 0);
  const int b = contrast.block();
  for (int y = 0; y < h; ++y) {
    const int gy = std::min(y / b, contrast.grid_height() - 1);
    for (int x = 0; x < w; ++x) {
      const int gx = std::min(x / b, contrast.grid_width() - 1);
      const float v = map[static_cast<std::size_t>(gy) * contrast.grid_width() + gx];
      grey[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(std::lround(255.0f * std::min(1.0f, v / top)));
    }
  }
  write_png(stem + "_conspicuity.png", w, h, 1, grey.data());
  std::vector<std::uint8_t> marked = rgb;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    const std::uint8_t c[3] = {255, static_cast<std::uint8_t>(k ? 255 : 0), static_cast<std::uint8_t>(k ? 255 : 0)};
    for (int a = 0; a < 360; ++a) {  // a ring of radius 8 and 9 px
      for (double r : {8.0, 9.0}) {
        const int x = picks[k].x + static_cast<int>(std::lround(r * std::cos(a * 0.0174533)));
        const int y = picks[k].y + static_cast<int>(std::lround(r * std::sin(a * 0.0174533)));
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        std::uint8_t* p = &marked[3 * (static_cast<std::size_t>(y) * w + x)];
        p[0] = c[0];
        p[1] = c[1];
        p[2] = c[2];
      }
    }
  }
  write_png(stem + "_points.png", w, h, 3, marked.data());
}

std::vector<std::uint8_t> read_png_rgba(const std::string& path, int& width, int& height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  width = spec.width;
  height = spec.height;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()))
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4, 255);
  for (std::size_t i = 0; i < static_cast<std::size_t>(width) * height; ++i)
    for (int c = 0; c < 4; ++c) {
      if (c < spec.nchannels) rgba[4 * i + c] = px[i * spec.nchannels + c];
      else if (c < 3) rgba[4 * i + c] = px[i * spec.nchannels];  // grey to all three
    }
  return rgba;
}

}  // namespace ava::viz
