#include "raster/shadow_maps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "raster/gl_uniforms.hpp"
#include "scene/shading_inputs.hpp"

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

// Transmission maps: 16 bytes a texel, the texels unfiltered (the receiver weighs them itself,
// raster_shaders.cpp). A placeholder (`placeholder`: 1 x 1) holds what a cleared map does.
void setupTransmissionTexture(const gl::Functions& gl, GLenum target, GLuint texture, int layers,
                              int size, bool placeholder) {
  gl.BindTexture(target, texture);
  const std::vector<float> cleared(placeholder ? 4 * std::size_t(layers) : 0, 1.0f);
  gl.TexImage3D(target, 0, GL_RGBA32F, size, size, layers, 0, GL_RGBA, GL_FLOAT,
                placeholder ? cleared.data() : nullptr);
  gl.TexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
}

bool transmits(const MaterialDesc& m) { return m.transmission != Color(0.0); }

// What the depth and the transmission programs share: the draws of the objects into one layer
// under `lightProjection`, the alpha-masked materials with their diffuse map's alpha (both
// programs discard the masked texels).
struct LayerDraws {
  const gl::Functions& gl;
  const Uniforms& u;
  const SceneDesc& scene;
  const SceneTextures& textures;
  const GpuTextures& gpuTextures;
  const GpuGeometry& geometry;

  // Binds the framebuffer's attachments for `layer` (no colour: GL_NONE).
  void attach(GLuint color, GLuint depth, int layer) const {
    if (color != 0) {
      gl.FramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, color, 0, layer);
    }
    gl.FramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth, 0, layer);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError(color != 0 ? "transmission-map framebuffer is incomplete"
                                   : "shadow-map framebuffer is incomplete");
    }
  }

  // The objects `drawn` selects; `perObject` sets the program's own uniforms of each.
  template <typename Select, typename PerObject>
  void draw(const Mat4& lightProjection, Select drawn, PerObject perObject) const {
    for (const DrawItem& item : geometry.items) {
      const MaterialDesc& m = scene.materials[item.object->material];
      if (!drawn(m)) continue;
      u.m4("uModelLightProjection", lightProjection * item.object->objectToWorld.matrix());
      cullFaces(gl, m, item.object->objectToWorld);
      perObject(item, m);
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

bool drawsTransmissionMaps(const SceneDesc& scene) {
  return scene.settings.shadows &&
         scene.settings.transmissiveShadows == TransmissiveShadows::Filtered &&
         std::any_of(scene.objects.begin(), scene.objects.end(),
                     [&](const ObjectDesc& o) { return transmits(scene.materials[o.material]); });
}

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
  maps.transmission = shadows && drawsTransmissionMaps(scene);
  if (maps.transmission) {
    // The transmission maps are four times the depth maps (RGBA32F against DEPTH32F).
    const double texels =
        double(mapSize) * double(mapSize) * double(directionalCount + 6 * cubeCount);
    checkMemoryBudget((4.0 + 16.0) * texels,
                      "the shadow and transmission maps (" + std::to_string(directionalCount) +
                          " directional, " + std::to_string(cubeCount) + " cube, " +
                          std::to_string(mapSize) + " texels a side)");
  }
  maps.directional = gl::Object(gl, gl::ObjectKind::Texture);
  maps.cube = gl::Object(gl, gl::ObjectKind::Texture);
  setupDepthTexture(gl, GL_TEXTURE_2D_ARRAY, maps.directional.id(), std::max(directionalCount, 1),
                    directionalCount > 0 ? mapSize : 1);
  setupDepthTexture(gl, GL_TEXTURE_CUBE_MAP_ARRAY, maps.cube.id(), 6 * std::max(cubeCount, 1),
                    cubeCount > 0 ? mapSize : 1);
  maps.directionalTransmission = gl::Object(gl, gl::ObjectKind::Texture);
  maps.cubeTransmission = gl::Object(gl, gl::ObjectKind::Texture);
  const bool directionalMaps = maps.transmission && directionalCount > 0;
  const bool cubeMaps = maps.transmission && cubeCount > 0;
  setupTransmissionTexture(gl, GL_TEXTURE_2D_ARRAY, maps.directionalTransmission.id(),
                           directionalMaps ? directionalCount : 1, directionalMaps ? mapSize : 1,
                           !directionalMaps);
  setupTransmissionTexture(gl, GL_TEXTURE_CUBE_MAP_ARRAY, maps.cubeTransmission.id(),
                           6 * (cubeMaps ? cubeCount : 1), cubeMaps ? mapSize : 1, !cubeMaps);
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
      maps.passes.push_back({maps.directional.id(), maps.directionalTransmission.id(),
                             maps.layer[l], l, projection * view});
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
        maps.passes.push_back({maps.cube.id(), maps.cubeTransmission.id(), 6 * maps.layer[l] + face,
                               l, projection * view});
      }
    }
  }
  return maps;
}

void renderShadowMaps(const GlContext& context, GLuint program, GLuint transmissionProgram,
                      const SceneDesc& scene, const SceneTextures& textures,
                      const GpuTextures& gpuTextures, const GpuGeometry& geometry,
                      const ShadowMaps& maps) {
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
  // With transmission maps the depth maps hold the opaque casters only.
  const bool transmission = maps.transmission;
  const LayerDraws depth{gl, u, scene, textures, gpuTextures, geometry};
  for (const ShadowMaps::Pass& p : maps.passes) {
    depth.attach(0, p.texture, p.layer);
    const float one = 1.0f;
    gl.ClearBufferfv(GL_DEPTH, 0, &one);
    depth.draw(
        p.lightProjection, [&](const MaterialDesc& m) { return !transmission || !transmits(m); },
        [](const DrawItem&, const MaterialDesc&) {});
  }
  context.check("shadow-map pass");
  if (transmission) {
    // Each layer's transmissive casters in front of its opaque ones: the layer's depth map is
    // the depth buffer, tested (with the depth pass's polygon offset, so both sides of the
    // test are offset alike) and not written. rgb multiplies (src x dst), alpha keeps the
    // nearest depth (GL_MIN ignores the factors). Cleared to (1, 1, 1, the far plane).
    const gl::Object transmissionFbo(gl, gl::ObjectKind::Framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, transmissionFbo.id());
    const GLenum color = GL_COLOR_ATTACHMENT0;
    gl.DrawBuffers(1, &color);
    gl.UseProgram(transmissionProgram);
    const Uniforms t{gl, transmissionProgram};
    t.i("uDiffuseMap", kFirstMapUnit);
    gl.DepthMask(GL_FALSE);
    gl.Enable(GL_BLEND);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_MIN);
    gl.BlendFuncSeparate(GL_DST_COLOR, GL_ZERO, GL_ONE, GL_ONE);
    const LayerDraws draws{gl, t, scene, textures, gpuTextures, geometry};
    for (const ShadowMaps::Pass& p : maps.passes) {
      draws.attach(p.transmissionTexture, p.texture, p.layer);
      const float cleared[4] = {1.0f, 1.0f, 1.0f, 1.0f};
      gl.ClearBufferfv(GL_COLOR, 0, cleared);
      t.light("uLight", shadingLight(scene.lights[p.light]));
      draws.draw(p.lightProjection, transmits, [&](const DrawItem& item, const MaterialDesc& m) {
        const Transform& toWorld = item.object->objectToWorld;
        t.m4("uModel", toWorld.matrix());
        t.m3("uNormalMatrix", glm::transpose(Mat3(toWorld.inverse())));  // (section 4.5)
        t.v3("uTransmission", m.transmission);
        t.f("uIor", m.ior);
        // gl_FrontFacing: the side the object's outward (counter-clockwise, 7.23) normal is
        // on, whatever the material's culling (cullFaces sets the winding only to cull).
        gl.FrontFace(toWorld.flipsHandedness() ? GL_CW : GL_CCW);
      });
    }
    gl.FrontFace(GL_CCW);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);  // GL's default, for the later passes
    gl.Disable(GL_BLEND);
    gl.DepthMask(GL_TRUE);
    context.check("transmission-map pass");
  }
  gl.Disable(GL_POLYGON_OFFSET_FILL);
}

}  // namespace crossray
