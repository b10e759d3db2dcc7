// OSMesa's GL, loaded at run time with dlopen (RTLD_LOCAL | RTLD_DEEPBIND) and
// reached only through this table of function pointers: the process may also
// hold VTK's X11 libGL (reports), and the two must not resolve each other's gl*
// symbols. No X server is involved: llvmpipe renders into memory.
#pragma once
#include <GL/gl.h>

#include <memory>
#include <string>

namespace ava::viz {

struct OsmesaGl {
  // OSMesa entry points.
  void* (*CreateContextExt)(GLenum format, GLint depth, GLint stencil, GLint accum, void* share) = nullptr;
  GLboolean (*MakeCurrent)(void* ctx, void* buffer, GLenum type, GLsizei w, GLsizei h) = nullptr;
  void (*DestroyContext)(void* ctx) = nullptr;
  void (*PixelStore)(GLint pname, GLint value) = nullptr;
  // GL 1.x, fixed function.
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei) = nullptr;
  void (*ClearColor)(GLclampf, GLclampf, GLclampf, GLclampf) = nullptr;
  void (*Clear)(GLbitfield) = nullptr;
  void (*Enable)(GLenum) = nullptr;
  void (*Disable)(GLenum) = nullptr;
  void (*DepthFunc)(GLenum) = nullptr;
  void (*ShadeModel)(GLenum) = nullptr;
  void (*MatrixMode)(GLenum) = nullptr;
  void (*LoadMatrixf)(const GLfloat*) = nullptr;
  void (*MultMatrixf)(const GLfloat*) = nullptr;
  void (*PushMatrix)() = nullptr;
  void (*PopMatrix)() = nullptr;
  void (*Lightfv)(GLenum, GLenum, const GLfloat*) = nullptr;
  void (*LightModelfv)(GLenum, const GLfloat*) = nullptr;
  void (*ColorMaterial)(GLenum, GLenum) = nullptr;
  void (*Color3f)(GLfloat, GLfloat, GLfloat) = nullptr;
  void (*Color3ub)(GLubyte, GLubyte, GLubyte) = nullptr;
  void (*Color4f)(GLfloat, GLfloat, GLfloat, GLfloat) = nullptr;
  void (*EnableClientState)(GLenum) = nullptr;
  void (*DisableClientState)(GLenum) = nullptr;
  void (*VertexPointer)(GLint, GLenum, GLsizei, const void*) = nullptr;
  void (*NormalPointer)(GLenum, GLsizei, const void*) = nullptr;
  void (*DrawElements)(GLenum, GLsizei, GLenum, const void*) = nullptr;
  void (*ReadPixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*) = nullptr;
  void (*Finish)() = nullptr;
  GLenum (*GetError)() = nullptr;
  void (*Hint)(GLenum, GLenum) = nullptr;
  void (*Scissor)(GLint, GLint, GLsizei, GLsizei) = nullptr;

  /// Loads libOSMesa and every entry point; throws std::runtime_error naming
  /// the package to install when the library is missing.
  static std::shared_ptr<const OsmesaGl> load();

 private:
  void* lib_ = nullptr;
};

}  // namespace ava::viz
