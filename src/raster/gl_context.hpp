#pragma once
// An offscreen OpenGL 4.5 core-profile context on OSMesa (Mesa's llvmpipe): made current on a
// 1x1 dummy buffer; everything is rendered into framebuffer objects. One per render call.
#include <memory>
#include <string>

#include "raster/gl_functions.hpp"

namespace crossray {

struct GlLimits {
  int maxRenderbufferSize = 0;
  int maxTextureSize = 0;
  int maxViewportWidth = 0, maxViewportHeight = 0;
  int maxSamples = 0;
  // The largest image side every one of the above allows.
  int maxImageSide() const;
};

class GlContext {
 public:
  // threads > 0 sets LP_NUM_THREADS first (llvmpipe reads it when its first screen is
  // created, so it applies to the first context of the process). Throws RenderError if no
  // 4.5 core context can be made or a function is missing.
  explicit GlContext(int threads = 0);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const gl::Functions& gl() const { return gl_; }
  const GlLimits& limits() const { return limits_; }
  std::string renderer() const;

  // Throws RenderError naming `stage` and the GL error codes if glGetError reports any.
  void check(const std::string& stage) const;

  // Compiles and links a program; a failure is a RenderError with `name` and the log.
  GLuint buildProgram(const std::string& name, const std::string& vertexSource,
                      const std::string& fragmentSource) const;

 private:
  GLuint compile(const std::string& name, GLenum type, const std::string& source) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  gl::Functions gl_;
  GlLimits limits_;
};

}  // namespace crossray
