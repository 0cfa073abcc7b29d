#include "raster/gl_context.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "math/errors.hpp"
#include "raster/osmesa_context.hpp"

namespace crossray {

int GlLimits::maxImageSide() const {
  return std::min({maxRenderbufferSize, maxTextureSize, maxViewportWidth, maxViewportHeight});
}

struct GlContext::Impl {
  osmesa::Context* context = nullptr;
};

GlContext::GlContext(int threads) : impl_(std::make_unique<Impl>()) {
  impl_->context = osmesa::create(threads);
  std::string missing;
#define CROSSRAY_GL_LOAD(type, name)                                  \
  gl_.name = reinterpret_cast<type>(osmesa::procAddress("gl" #name)); \
  if (!gl_.name) missing += " gl" #name;
  CROSSRAY_GL_FUNCTIONS(CROSSRAY_GL_LOAD)
#undef CROSSRAY_GL_LOAD
  if (!missing.empty()) {
    osmesa::destroy(impl_->context);
    throw RenderError("OpenGL functions missing from OSMesa:" + missing);
  }
  GLint viewport[2] = {0, 0};
  gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &limits_.maxRenderbufferSize);
  gl_.GetIntegerv(GL_MAX_TEXTURE_SIZE, &limits_.maxTextureSize);
  gl_.GetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  gl_.GetIntegerv(GL_MAX_SAMPLES, &limits_.maxSamples);
  limits_.maxViewportWidth = viewport[0];
  limits_.maxViewportHeight = viewport[1];
  check("context limits");
}

GlContext::~GlContext() { osmesa::destroy(impl_->context); }

std::string GlContext::renderer() const {
  const GLubyte* text = gl_.GetString(GL_RENDERER);
  return text ? reinterpret_cast<const char*>(text) : "unknown";
}

void GlContext::check(const std::string& stage) const {
  std::string codes;
  for (int i = 0; i < 16; ++i) {  // GL queues at most one error per flag; 16 is plenty
    const GLenum error = gl_.GetError();
    if (error == GL_NO_ERROR) break;
    char text[16];
    std::snprintf(text, sizeof text, " 0x%04X", error);
    codes += text;
  }
  if (!codes.empty()) throw RenderError("OpenGL error after " + stage + ":" + codes);
}

GLuint GlContext::compile(const std::string& name, GLenum type, const std::string& source) const {
  const GLuint shader = gl_.CreateShader(type);
  const char* text = source.c_str();
  gl_.ShaderSource(shader, 1, &text, nullptr);
  gl_.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl_.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(std::max(length, 1)), '\0');
    gl_.GetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
    gl_.DeleteShader(shader);
    throw RenderError("shader '" + name + "' failed to compile:\n" + log.data());
  }
  return shader;
}

GLuint GlContext::buildProgram(const std::string& name, const std::string& vertexSource,
                               const std::string& fragmentSource) const {
  const GLuint vertex = compile(name + ".vert", GL_VERTEX_SHADER, vertexSource);
  GLuint fragment = 0;
  try {
    fragment = compile(name + ".frag", GL_FRAGMENT_SHADER, fragmentSource);
  } catch (...) {
    gl_.DeleteShader(vertex);
    throw;
  }
  const GLuint program = gl_.CreateProgram();
  gl_.AttachShader(program, vertex);
  gl_.AttachShader(program, fragment);
  gl_.LinkProgram(program);
  gl_.DeleteShader(vertex);
  gl_.DeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl_.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl_.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(std::max(length, 1)), '\0');
    gl_.GetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
    gl_.DeleteProgram(program);
    throw RenderError("program '" + name + "' failed to link:\n" + log.data());
  }
  check("building program '" + name + "'");
  return program;
}

}  // namespace crossray
