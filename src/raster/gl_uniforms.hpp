#pragma once
// Uniform setters on one program, by location or by name (a location looked up each time; a
// missing name is -1, which GL ignores). Doubles go to GL as floats.
#include <string>

#include "math/types.hpp"
#include "raster/gl_functions.hpp"
#include "shading/brdf.hpp"

namespace crossray {

struct Uniforms {
  const gl::Functions& gl;
  GLuint program;
  GLint at(const std::string& name) const { return gl.GetUniformLocation(program, name.c_str()); }
  void i(GLint at, int v) const { gl.Uniform1i(at, v); }
  void f(GLint at, double v) const { gl.Uniform1f(at, float(v)); }
  void v2(GLint at, const Vec2& v) const { gl.Uniform2f(at, float(v.x), float(v.y)); }
  void v3(GLint at, const Vec3& v) const { gl.Uniform3f(at, float(v.x), float(v.y), float(v.z)); }
  void m4(GLint at, const Mat4& m) const {
    const Mat4f f(m);
    gl.UniformMatrix4fv(at, 1, GL_FALSE, &f[0][0]);
  }
  void m3(GLint at, const Mat3& m) const {
    const glm::mat3 f(m);
    gl.UniformMatrix3fv(at, 1, GL_FALSE, &f[0][0]);
  }
  void i(const std::string& n, int v) const { i(at(n), v); }
  void f(const std::string& n, double v) const { f(at(n), v); }
  void v3(const std::string& n, const Vec3& v) const { v3(at(n), v); }
  void m4(const std::string& n, const Mat4& m) const { m4(at(n), m); }
  void m3(const std::string& n, const Mat3& m) const { m3(at(n), m); }
  // The members of the shared source's Light struct (shading/lights.glsl) named `n`.
  void light(const std::string& n, const brdf::Light& l) const {
    const auto member = [&n](const char* name) {
      std::string full = n;
      full += name;
      return full;
    };
    i(member(".type"), l.type);
    v3(member(".position"), l.position);
    v3(member(".direction"), l.direction);
    v3(member(".color"), l.color);
    v3(member(".attenuation"), l.attenuation);
    f(member(".spotExponent"), l.spotExponent);
    i(member(".spotFalloff"), l.spotFalloff);
    f(member(".cosInner"), l.cosInner);
    f(member(".cosOuter"), l.cosOuter);
  }
};

}  // namespace crossray
