#pragma once
// Owning handles for OpenGL objects: each deletes its object when it goes out of scope, so a
// throw between making an object and the end of a render does not skip the cleanup. A handle
// must not outlive its context: declare it after the GlContext it came from.
#include <utility>

#include "raster/gl_functions.hpp"

namespace crossray::gl {

enum class ObjectKind { Texture, Buffer, VertexArray, Framebuffer, Renderbuffer, Program };

class Object {
 public:
  Object() = default;
  // Generates a new object of `kind` (not Program: programs come from GlContext::buildProgram).
  Object(const Functions& gl, ObjectKind kind) : gl_(&gl), kind_(kind) {
    switch (kind) {
      case ObjectKind::Texture: gl.GenTextures(1, &id_); break;
      case ObjectKind::Buffer: gl.GenBuffers(1, &id_); break;
      case ObjectKind::VertexArray: gl.GenVertexArrays(1, &id_); break;
      case ObjectKind::Framebuffer: gl.GenFramebuffers(1, &id_); break;
      case ObjectKind::Renderbuffer: gl.GenRenderbuffers(1, &id_); break;
      case ObjectKind::Program: break;
    }
  }
  // Takes ownership of an existing object (a linked program).
  static Object adopt(const Functions& gl, ObjectKind kind, GLuint id) {
    Object o;
    o.gl_ = &gl;
    o.kind_ = kind;
    o.id_ = id;
    return o;
  }
  ~Object() { reset(); }
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& other) noexcept
      : gl_(other.gl_), kind_(other.kind_), id_(std::exchange(other.id_, 0)) {}
  Object& operator=(Object&& other) noexcept {
    if (this != &other) {
      reset();
      gl_ = other.gl_;
      kind_ = other.kind_;
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }

  GLuint id() const { return id_; }

 private:
  void reset() {
    if (id_ == 0) return;
    switch (kind_) {
      case ObjectKind::Texture: gl_->DeleteTextures(1, &id_); break;
      case ObjectKind::Buffer: gl_->DeleteBuffers(1, &id_); break;
      case ObjectKind::VertexArray: gl_->DeleteVertexArrays(1, &id_); break;
      case ObjectKind::Framebuffer: gl_->DeleteFramebuffers(1, &id_); break;
      case ObjectKind::Renderbuffer: gl_->DeleteRenderbuffers(1, &id_); break;
      case ObjectKind::Program: gl_->DeleteProgram(id_); break;
    }
    id_ = 0;
  }

  const Functions* gl_ = nullptr;
  ObjectKind kind_ = ObjectKind::Texture;
  GLuint id_ = 0;
};

}  // namespace crossray::gl
