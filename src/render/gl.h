#pragma once
/// @file
/// The off-screen OpenGL context (OSMesa, core profile 3.3; Mesa's llvmpipe gives
/// 4.5 here) and the GL functions the renderer uses, fetched through
/// OSMesaGetProcAddress so that no other libGL in the process can intercept them.
///
/// A context costs a few tenths of a second to create, so each thread makes one on
/// first use and keeps it (ThreadContext); a context never holds per-run data — the
/// renderer creates and frees its own objects in it. Works with no X server and no
/// DISPLAY.

#include <memory>
#include <string>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

namespace formica::render {

// Every GL entry point used, as X(name). Types come from the prototypes in gl.h/glext.h.
#define FORMICA_GL_FUNCTIONS(X)                                                              \
  X(GenVertexArrays) X(BindVertexArray) X(DeleteVertexArrays) X(GenBuffers) X(BindBuffer)    \
  X(BufferData) X(BufferSubData) X(DeleteBuffers) X(EnableVertexAttribArray)                 \
  X(VertexAttribPointer) X(VertexAttribIPointer) X(VertexAttribDivisor) X(CreateShader)      \
  X(ShaderSource) X(CompileShader) X(GetShaderiv) X(GetShaderInfoLog) X(CreateProgram)       \
  X(AttachShader) X(LinkProgram) X(GetProgramiv) X(GetProgramInfoLog) X(DeleteShader)       \
  X(DeleteProgram) X(UseProgram) X(GetUniformLocation) X(Uniform1i) X(Uniform1f)             \
  X(Uniform3f) X(Uniform4f) X(UniformMatrix4fv) X(GenTextures) X(BindTexture) X(TexImage2D)  \
  X(TexImage3D) X(TexParameteri) X(GenerateMipmap) X(ActiveTexture) X(DeleteTextures)        \
  X(GenFramebuffers) X(BindFramebuffer) X(FramebufferRenderbuffer)                           \
  X(CheckFramebufferStatus) X(DeleteFramebuffers) X(GenRenderbuffers) X(BindRenderbuffer)    \
  X(RenderbufferStorage) X(RenderbufferStorageMultisample) X(DeleteRenderbuffers)            \
  X(BlitFramebuffer) X(Viewport) X(ClearColor) X(Clear) X(Enable) X(Disable) X(CullFace)     \
  X(DepthFunc) X(DrawElements) X(DrawElementsInstanced) X(ReadPixels) X(PixelStorei)         \
  X(Finish) X(GetError) X(GetString) X(ReadBuffer) X(PolygonOffset) X(DepthMask) X(Scissor)

/// The GL functions of one context.
struct GlFunctions {
#define FORMICA_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  FORMICA_GL_FUNCTIONS(FORMICA_GL_MEMBER)
#undef FORMICA_GL_MEMBER
};

/// One OSMesa context, current on the thread that made it.
class GlContext {
 public:
  /// Creates a core-profile context and makes it current on this thread. Throws
  /// std::runtime_error saying why if OSMesa cannot make one.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread (the thread that made it).
  void MakeCurrent();
  const GlFunctions& gl() const { return gl_; }
  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string description() const { return description_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlFunctions gl_;
  std::string description_;
};

/// This thread's context, made on first use and kept until the thread ends.
/// Throws std::runtime_error if no off-screen context can be made.
GlContext& ThreadContext();

/// True if an off-screen context can be made here; otherwise `why` says why (tests
/// skip with it).
bool OffscreenAvailable(std::string* why = nullptr);

/// Rasteriser threads for Mesa's llvmpipe, for contexts made after this call: 0
/// rasterises in the calling thread (one core per evaluation; the default), n > 0
/// uses n helper threads (the render command's overview video). A value in the
/// environment (LP_NUM_THREADS) always wins.
void SetRasterThreads(int n);

/// Throws std::runtime_error naming `what` and the GL error if one is pending.
void CheckGl(const GlFunctions& gl, const char* what);

}  // namespace formica::render
