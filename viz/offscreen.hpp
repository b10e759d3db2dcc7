// VTK render windows drawn offscreen (under the X display an XDisplay holds),
// read back into memory and written as PNG through OpenImageIO.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkRenderWindow;

namespace ava::viz {

class XDisplay;

/// 8-bit RGB pixels, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes a pixel
  const std::uint8_t* at(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
  std::uint8_t* at(int x, int y) { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

/// An offscreen render window of width x height pixels, multisampling off
/// (pixels are compared in tests), on the display `d` holds.
vtkSmartPointer<vtkRenderWindow> make_offscreen_window(const XDisplay& d, int width, int height);

/// Renders `win` and reads its colour buffer back.
Image capture(vtkRenderWindow* win);

/// Writes `img` to `path` (temporary name, then rename). Throws std::runtime_error.
void write_png(const std::string& path, const Image& img);
/// Reads a PNG as RGB (tests, and key-frame insets).
Image read_png_rgb(const std::string& path);

/// Pastes `src` into `dst` with its top-left corner at (x, y), clipped, with a
/// `border`-pixel frame of colour `frame`.
void paste(Image& dst, const Image& src, int x, int y, int border = 2, std::uint8_t frame = 255);

/// Box-filtered downscale by an integer factor >= 1.
Image downscale(const Image& src, int factor);

}  // namespace ava::viz
