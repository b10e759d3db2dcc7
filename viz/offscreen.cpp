#include "viz/offscreen.hpp"

#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <stdexcept>
#ifdef AVA_SANITIZE
#include <dlfcn.h>
#include <limits.h>

#include <string>
#endif

#include "viz/headless.hpp"
#include "viz/png.hpp"

namespace ava::viz {

#ifdef AVA_SANITIZE
namespace {
// LeakSanitizer scans the globals of loaded libraries only, and GLX unloads
// Mesa's driver when a display closes: what only its globals held would then
// read as leaked from an unknown module. Keep them loaded in this build.
void keep_gl_drivers_loaded() {
  void* glx = dlopen("libGLX_mesa.so.0", RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  char dir[PATH_MAX] = {};
  if (!glx || dlinfo(glx, RTLD_DI_ORIGIN, dir) != 0) return;
  dlopen((std::string(dir) + "/dri/swrast_dri.so").c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
}
}  // namespace
#endif

vtkSmartPointer<vtkRenderWindow> make_offscreen_window(const XDisplay& d, int width, int height) {
  if (d.name().empty()) throw std::logic_error("make_offscreen_window: no display");
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("render window size out of [16, 8192]");
#ifdef AVA_SANITIZE
  keep_gl_drivers_loaded();
#endif
  auto win = vtkSmartPointer<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetMultiSamples(0);
  win->SetSize(width, height);
  return win;
}

Image capture(vtkRenderWindow* win) {
  // OSMesa (the agent's snapshot) and VTK's GLX share Mesa's current-context
  // slot; VTK trusts glXGetCurrentContext and would skip re-binding its own
  // after a snapshot, then draw into freed state. Bind it again explicitly.
  win->ReleaseCurrent();
  win->MakeCurrent();
  win->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* im = grab->GetOutput();
  int dims[3];
  im->GetDimensions(dims);
  Image out;
  out.width = dims[0];
  out.height = dims[1];
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  auto* src = static_cast<const std::uint8_t*>(im->GetScalarPointer());
  if (!src || im->GetNumberOfScalarComponents() != 3) throw std::runtime_error("render read-back gave no RGB pixels");
  const std::size_t row = static_cast<std::size_t>(out.width) * 3;
  for (int y = 0; y < out.height; ++y)  // VTK's rows go bottom to top
    std::copy_n(src + static_cast<std::size_t>(out.height - 1 - y) * row, row, &out.rgb[static_cast<std::size_t>(y) * row]);
  return out;
}

void write_png(const std::string& path, const Image& img) {
  write_png(path, img.width, img.height, 3, img.rgb.data());
}

Image read_png_rgb(const std::string& path) {
  Image out;
  const std::vector<std::uint8_t> rgba = read_png_rgba(path, out.width, out.height);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (std::size_t i = 0, n = static_cast<std::size_t>(out.width) * out.height; i < n; ++i)
    std::copy_n(&rgba[4 * i], 3, &out.rgb[3 * i]);
  return out;
}

void paste(Image& dst, const Image& src, int x0, int y0, int border, std::uint8_t frame) {
  for (int y = -border; y < src.height + border; ++y) {
    const int dy = y0 + y;
    if (dy < 0 || dy >= dst.height) continue;
    for (int x = -border; x < src.width + border; ++x) {
      const int dx = x0 + x;
      if (dx < 0 || dx >= dst.width) continue;
      std::uint8_t* d = dst.at(dx, dy);
      if (x < 0 || y < 0 || x >= src.width || y >= src.height) d[0] = d[1] = d[2] = frame;
      else std::copy_n(src.at(x, y), 3, d);
    }
  }
}

Image downscale(const Image& src, int f) {
  if (f <= 1) return src;
  Image out;
  out.width = src.width / f;
  out.height = src.height / f;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) sum += src.at(x * f + i, y * f + j)[c];
        out.at(x, y)[c] = static_cast<std::uint8_t>((sum + f * f / 2) / (f * f));
      }
  return out;
}

}  // namespace ava::viz
