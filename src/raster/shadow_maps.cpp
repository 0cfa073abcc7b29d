#include "raster/shadow_maps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "math/errors.hpp"
#include "raster/gl_uniforms.hpp"

namespace crossray {

namespace {

// The six cube faces in GL's order (+x, -x, +y, -y, +z, -z) with the up vectors that match
// the cube-map face selection and (s, t) orientation of the GL specification (8.13).
const std::array<std::pair<Vec3, Vec3>, 6> kCubeFaces = {{
    {{1, 0, 0}, {0, -1, 0}},
    {{-1, 0, 0}, {0, -1, 0}},
    {{0, 1, 0}, {0, 0, 1}},
    {{0, -1, 0}, {0, 0, -1}},
    {{0, 0, 1}, {0, -1, 0}},
    {{0, 0, -1}, {0, -1, 0}},
}};

void setupDepthTexture(const gl::Functions& gl, GLenum target, GLuint texture, int layers,
                       int size) {
  gl.BindTexture(target, texture);
  gl.TexImage3D(target, 0, GL_DEPTH_COMPONENT32F, size, size, layers, 0, GL_DEPTH_COMPONENT,
                GL_FLOAT, nullptr);
  // Bilinear percentage-closer filtering: four comparisons weighted (shadow_maps.hpp).
  gl.TexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);  // §10.2.2
  gl.TexParameteri(target, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
}

// The shadow program's draws into one layer of a depth texture: cleared, then every object's
// depth under `lightProjection` (alpha-masked materials with their diffuse map's alpha).
struct ShadowPass {
  const gl::Functions& gl;
  const Uniforms& u;
  const SceneDesc& scene;
  const SceneTextures& textures;
  const GpuTextures& gpuTextures;
  const GpuGeometry& geometry;

  void renderLayer(GLuint texture, int layer, const Mat4& lightProjection) const {
    gl.FramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, texture, 0, layer);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("shadow-map framebuffer is incomplete");
    }
    const float one = 1.0f;
    gl.ClearBufferfv(GL_DEPTH, 0, &one);
    for (const DrawItem& item : geometry.items) {
      const MaterialDesc& m = scene.materials[item.object->material];
      u.m4("uModelLightProjection", lightProjection * item.object->objectToWorld.matrix());
      cullFaces(gl, m, item.object->objectToWorld);
      const std::shared_ptr<const MipChain>& diffuse =
          textures.material(item.object->material).diffuse;
      // Blended casters stop light where their alpha reaches kBlendSolidAlpha, as the tracer's
      // shadow rays (alphaAdmits).
      u.i("uAlphaMask", m.alphaMode != AlphaMode::Opaque ? 1 : 0);
      u.f("uAlpha", m.alpha);
      u.f("uAlphaCutoff", m.alphaMode == AlphaMode::Blend ? kBlendSolidAlpha : m.alphaCutoff);
      u.i("uHasDiffuseMap", diffuse ? 1 : 0);
      gl.ActiveTexture(GLenum(GL_TEXTURE0 + kFirstMapUnit));
      if (diffuse) {
        const TextureBinding& b = *m.diffuseMap;
        bindMap(gl, gpuTextures.texture(diffuse), b);
        gl.Uniform2f(u.at("uMapOffset"), float(b.offset.x), float(b.offset.y));
        u.f("uMapRotation", b.rotation);
        gl.Uniform2f(u.at("uMapScale"), float(b.scale.x), float(b.scale.y));
      } else {
        gl.BindTexture(GL_TEXTURE_2D, gpuTextures.placeholder());
      }
      gl.BindVertexArray(item.mesh->vao.id());
      gl.DrawElements(GL_TRIANGLES, item.mesh->indexCount, GL_UNSIGNED_INT, nullptr);
    }
    gl.Disable(GL_CULL_FACE);
  }
};

}  // namespace

ShadowMaps allocateShadowMaps(const GlContext& context, const SceneDesc& scene,
                              const GpuGeometry& geometry, int mapSize) {
  const gl::Functions& gl = context.gl();
  const bool shadows = scene.settings.shadows && !geometry.items.empty();
  ShadowMaps maps;
  maps.mapSize = mapSize;
  maps.layer.assign(scene.lights.size(), -1);
  maps.lightMatrix.assign(scene.lights.size(), Mat4(1.0));
  maps.lightNearFar.assign(scene.lights.size(), Vec2(0.0));
  maps.texelWidth.assign(scene.lights.size(), 0.0);
  int directionalCount = 0, cubeCount = 0;
  if (shadows) {
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      maps.layer[l] =
          scene.lights[l].type == LightType::Directional ? directionalCount++ : cubeCount++;
    }
  }
  maps.directional = gl::Object(gl, gl::ObjectKind::Texture);
  maps.cube = gl::Object(gl, gl::ObjectKind::Texture);
  setupDepthTexture(gl, GL_TEXTURE_2D_ARRAY, maps.directional.id(), std::max(directionalCount, 1),
                    directionalCount > 0 ? mapSize : 1);
  setupDepthTexture(gl, GL_TEXTURE_CUBE_MAP_ARRAY, maps.cube.id(), 6 * std::max(cubeCount, 1),
                    cubeCount > 0 ? mapSize : 1);
  context.check("shadow-map allocation");
  if (directionalCount + cubeCount == 0) return maps;

  const Bounds3& worldBounds = geometry.worldBounds;
  const Vec3 center =
      worldBounds.empty() ? Vec3(0.0) : 0.5 * (worldBounds.lower + worldBounds.upper);
  const double radius =
      worldBounds.empty()
          ? 1.0
          : std::max(0.5 * glm::length(worldBounds.upper - worldBounds.lower), 1e-6);
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const LightDesc& light = scene.lights[l];
    if (light.type == LightType::Directional) {
      // Light frame with -z along the light's direction; a box around the whole scene.
      const Vec3& dir = light.direction;  // unit (unitLightDirection)
      const Vec3 up = std::abs(dir.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
      const Mat4 view = glm::lookAt(center - 2.0 * radius * dir, center, up);
      const Mat4 projection = glm::ortho(-radius, radius, -radius, radius, radius, 3.0 * radius);
      const Mat4 viewport = glm::translate(Mat4(1.0), Vec3(0.5)) * glm::scale(Mat4(1.0), Vec3(0.5));
      maps.lightMatrix[l] = viewport * projection * view;  // (10.2)
      maps.texelWidth[l] = 2.0 * radius / double(mapSize);
      maps.passes.push_back({maps.directional.id(), maps.layer[l], projection * view});
    } else {
      const double farthest = glm::length(glm::abs(light.position - center)) + radius;
      const double nearPlane = std::max(1e-4 * farthest, 1e-6);
      const double farPlane = farthest * 1.01;
      maps.lightNearFar[l] = Vec2(nearPlane, farPlane);
      maps.texelWidth[l] = 2.0 / double(mapSize);
      const Mat4 projection = glm::perspective(0.5 * kPi, 1.0, nearPlane, farPlane);  // (5.52)
      for (int face = 0; face < 6; ++face) {
        const Mat4 view =
            glm::lookAt(light.position, light.position + kCubeFaces[std::size_t(face)].first,
                        kCubeFaces[std::size_t(face)].second);
        maps.passes.push_back({maps.cube.id(), 6 * maps.layer[l] + face, projection * view});
      }
    }
  }
  return maps;
}

void renderShadowMaps(const GlContext& context, GLuint program, const SceneDesc& scene,
                      const SceneTextures& textures, const GpuTextures& gpuTextures,
                      const GpuGeometry& geometry, const ShadowMaps& maps) {
  if (maps.passes.empty()) return;
  const gl::Functions& gl = context.gl();
  const gl::Object shadowFbo(gl, gl::ObjectKind::Framebuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, shadowFbo.id());
  const GLenum none = GL_NONE;
  gl.DrawBuffers(1, &none);
  gl.ReadBuffer(GL_NONE);
  gl.UseProgram(program);
  const Uniforms u{gl, program};
  u.i("uDiffuseMap", kFirstMapUnit);
  gl.Viewport(0, 0, maps.mapSize, maps.mapSize);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(kShadowOffsetFactor, 1.0f);  // §10.2.3
  const ShadowPass pass{gl, u, scene, textures, gpuTextures, geometry};
  for (const ShadowMaps::Pass& p : maps.passes)
    pass.renderLayer(p.texture, p.layer, p.lightProjection);
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  context.check("shadow-map pass");
}

}  // namespace crossray
