#include "raster/raster_render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "raster/gl_context.hpp"
#include "raster/gl_handles.hpp"
#include "raster/gl_uniforms.hpp"
#include "raster/gpu_scene.hpp"
#include "raster/planar_mirrors.hpp"
#include "raster/raster_session.hpp"
#include "raster/raster_shaders.hpp"
#include "raster/raster_testing.hpp"
#include "raster/shadow_maps.hpp"
#include "scene/camera.hpp"
#include "scene/scene_textures.hpp"
#include "scene/shading_inputs.hpp"
#include "shading/brdf_glsl_source.hpp"

namespace crossray {

namespace {

using brdf::kMaxLights;

std::string fragmentSource(const std::string& own) {
  return "#version 450 core\n" + sharedShadingGlsl() + raster_shaders::kFragmentCommon + own;
}

const char* const kMapSamplers[kMapCount] = {"uDiffuseMap",   "uGlossMap",     "uEmissionMap",
                                             "uRoughnessMap", "uOcclusionMap", "uNormalMap",
                                             "uHeightMap"};

std::string indexed(const char* base, int k) {
  char text[64];
  std::snprintf(text, sizeof text, "%s[%d]", base, k);
  return std::string(text);
}

// The main program's per-object uniforms (transform, material, maps), located once for the
// draws of every pass.
struct ObjectUniforms {
  explicit ObjectUniforms(const Uniforms& u)
      : model(u.at("uModel")),
        modelViewProjection(u.at("uModelViewProjection")),
        normalMatrix(u.at("uNormalMatrix")),
        handedness(u.at("uHandedness")),
        objectId(u.at("uObjectId")),
        brdfModel(u.at("uMaterial.model")),
        emission(u.at("uMaterial.emission")),
        diffuse(u.at("uMaterial.diffuse")),
        specular(u.at("uMaterial.specular")),
        shininess(u.at("uMaterial.shininess")),
        mx(u.at("uMaterial.mx")),
        my(u.at("uMaterial.my")),
        diffuseFraction(u.at("uMaterial.k")),
        metallic(u.at("uMaterial.metallic")),
        roughness(u.at("uMaterial.roughness")),
        occlusionStrength(u.at("uMaterial.occlusionStrength")),
        normalScale(u.at("uNormalScale")),
        bumpScale(u.at("uBumpScale")),
        mirror(u.at("uMirror")),
        hasReflection(u.at("uHasReflection")),
        alphaMask(u.at("uAlphaMask")),
        alpha(u.at("uAlpha")),
        alphaCutoff(u.at("uAlphaCutoff")),
        blendPass(u.at("uBlendPass")) {
    for (int map = 0; map < kMapCount; ++map) {
      hasMap[map] = u.at(indexed("uHasMap", map));
      mapOffset[map] = u.at(indexed("uMapOffset", map));
      mapRotation[map] = u.at(indexed("uMapRotation", map));
      mapScale[map] = u.at(indexed("uMapScale", map));
    }
  }
  GLint model, modelViewProjection, normalMatrix, handedness, objectId;
  GLint brdfModel, emission, diffuse, specular, shininess, mx, my, diffuseFraction, metallic,
      roughness, occlusionStrength;
  GLint normalScale, bumpScale, mirror, hasReflection, alphaMask, alpha, alphaCutoff, blendPass;
  GLint hasMap[kMapCount], mapOffset[kMapCount], mapRotation[kMapCount], mapScale[kMapCount];
};

// The objects (by id) the raster path reflects the scene in: the planar mirrors, when the
// scene's recursion is on (max depth 0 is the direct-lighting image, as the tracer's).
std::vector<std::uint32_t> planarMirrorIds(const SceneDesc& scene) {
  std::vector<std::uint32_t> ids;
  if (scene.settings.maxDepth <= 0) return ids;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    if (planarMirrorPlane(scene, scene.objects[o])) ids.push_back(std::uint32_t(o + 1));
  }
  return ids;
}

// The options a render can be refused for before a GL context exists.
void checkOptions(const SceneDesc& scene, const RasterOptions& options) {
  if (options.tessellationLevel &&
      (*options.tessellationLevel < 1 || *options.tessellationLevel > 256)) {
    throw InputError("tessellation level " + std::to_string(*options.tessellationLevel) +
                     " is outside [1, 256]");
  }
  if (options.samples < 1) {
    throw InputError("samples per pixel " + std::to_string(options.samples) + " is below 1");
  }
  if (scene.lights.size() > std::size_t(kMaxLights)) {
    throw InputError("the raster path shades at most " + std::to_string(kMaxLights) +
                     " lights; the scene has " + std::to_string(scene.lights.size()));
  }
}

// The driver's limits (OSMesa draws nothing, without an error, into buffers larger than
// them) and the memory budget of the frame.
void checkLimits(const GlLimits& limits, int width, int height, const RasterOptions& options,
                 std::size_t mirrors) {
  const int maxSide = limits.maxImageSide();
  if (width > maxSide || height > maxSide) {
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " exceeds the OpenGL driver's limit of " + std::to_string(maxSide) +
                     " pixels per side (GL_MAX_RENDERBUFFER_SIZE " +
                     std::to_string(limits.maxRenderbufferSize) + ", GL_MAX_TEXTURE_SIZE " +
                     std::to_string(limits.maxTextureSize) + ", GL_MAX_VIEWPORT_DIMS " +
                     std::to_string(limits.maxViewportWidth) + "x" +
                     std::to_string(limits.maxViewportHeight) + ")");
  }
  if (options.shadowMapSize < 1 || options.shadowMapSize > limits.maxTextureSize) {
    throw InputError("shadow-map size " + std::to_string(options.shadowMapSize) +
                     " is outside [1, " + std::to_string(limits.maxTextureSize) +
                     "] (GL_MAX_TEXTURE_SIZE)");
  }
  const int samples = options.samples;
  if (samples > limits.maxSamples && samples > 1) {
    throw InputError("samples per pixel " + std::to_string(samples) +
                     " exceeds the driver's GL_MAX_SAMPLES " + std::to_string(limits.maxSamples));
  }
  // Per pixel and sample: the colour, depth and AOV attachments (56 bytes); per pixel the
  // resolved copy, the read-back frame, the output image and the writer's copy (48 each); per
  // planar mirror its reflected image and depth (20).
  checkMemoryBudget(
      (56.0 * samples + 4.0 * 48.0 + 20.0 * double(mirrors)) * double(width) * double(height),
      "the " + std::to_string(width) + "x" + std::to_string(height) + " frame at " +
          std::to_string(samples) + " samples (GL buffers, AOVs, output image)");
}

// What the scene's materials, lights and environment use, as GLSL constants before the main
// and shadow fragment shaders' own code. llvmpipe runs both sides of a branch on a uniform,
// masked, so every fragment would pay the texture lookups of map kinds no material has, the
// alpha test no material asks for and shadow maps no light has; with these constants the
// compiler drops the branches that are false for every object, and only those.
std::string sceneConstants(const SceneDesc& scene, const SceneTextures& textures,
                           bool planarMirrors) {
  bool hasMap[kMapCount] = {};
  bool alphaMask = false;
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const MaterialTextures& t = textures.material(std::uint32_t(m));
    const std::shared_ptr<const MipChain>* chains[kMapCount] = {
        &t.diffuse, &t.gloss, &t.emission, &t.roughness, &t.occlusion, &t.normal, &t.height};
    for (int k = 0; k < kMapCount; ++k) hasMap[k] = hasMap[k] || bool(*chains[k]);
    alphaMask = alphaMask || scene.materials[m].alphaMode != AlphaMode::Opaque;
  }
  // As renderShadowMaps assigns the layers: every light when shadows are on and there are
  // objects.
  const bool shadows = scene.settings.shadows && !scene.objects.empty();
  bool directionalShadows = false, cubeShadows = false;
  for (const LightDesc& light : scene.lights) {
    (light.type == LightType::Directional ? directionalShadows : cubeShadows) = shadows;
  }
  const bool reflectsEnvironment = textures.environment() && scene.settings.maxDepth > 0;
  const auto text = [](bool b) { return b ? "true" : "false"; };
  std::string constants = "const bool kSceneHasMap[" + std::to_string(kMapCount) + "] = bool[](";
  for (int k = 0; k < kMapCount; ++k) constants += std::string(k ? ", " : "") + text(hasMap[k]);
  constants += ");\n";
  constants += std::string("const bool kSceneAlphaMask = ") + text(alphaMask) + ";\n";
  constants += "const float kBlendSolidAlpha = " + std::to_string(kBlendSolidAlpha) + ";\n";
  constants +=
      std::string("const bool kSceneDirectionalShadows = ") + text(directionalShadows) + ";\n";
  constants += std::string("const bool kSceneCubeShadows = ") + text(cubeShadows) + ";\n";
  constants += "const int kShadowPcfKernel = " + std::to_string(kShadowPcfKernel) + ";\n";
  constants += "const float kShadowTexelBias = " + std::to_string(kShadowTexelBias) + ";\n";
  constants += "const float kShadowOffsetFactor = " + std::to_string(kShadowOffsetFactor) + ";\n";
  constants += std::string("const bool kSceneTransmissionMaps = ") +
               text(drawsTransmissionMaps(scene)) + ";\n";
  constants +=
      std::string("const bool kSceneReflectsEnvironment = ") + text(reflectsEnvironment) + ";\n";
  constants += std::string("const bool kScenePlanarMirrors = ") + text(planarMirrors) + ";\n";
  return constants;
}

// The programs of the passes; the background's only with an environment, the transmission
// maps' only with them.
struct Programs {
  gl::Object main, shadow, transmission, background;
};

Programs buildPrograms(const GlContext& context, const std::string& constants,
                       const std::string& mainFragment, bool environment, bool transmission) {
  const auto program = [&](const std::string& name, const char* vertex,
                           const std::string& fragment) {
    return gl::Object::adopt(context.gl(), gl::ObjectKind::Program,
                             context.buildProgram(name, vertex, fragmentSource(fragment)));
  };
  Programs programs;
  programs.main = program("raster_main", raster_shaders::kMainVertex, constants + mainFragment);
  programs.shadow =
      program("raster_shadow", raster_shaders::kShadowVertex,
              constants + raster_shaders::kCasterAlphaTest + raster_shaders::kShadowFragment);
  if (transmission) {
    programs.transmission = program(
        "raster_transmission", raster_shaders::kTransmissionVertex,
        constants + raster_shaders::kCasterAlphaTest + raster_shaders::kTransmissionFragment);
  }
  if (environment) {
    programs.background = program("raster_background", raster_shaders::kProbeVertex,
                                  raster_shaders::kBackgroundFragment);
  }
  return programs;
}

// The frame's layers as the main program's render targets: beauty, depth, normal, albedo, id.
constexpr int kLayerCount = 5;
const GLenum kAttachments[kLayerCount] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                          GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3,
                                          GL_COLOR_ATTACHMENT4};

// Main framebuffer: RGBA32F beauty and the AOVs as multiple render targets, and its depth.
struct FrameTargets {
  std::vector<gl::Object> renderbuffers;  // the five layers, then depth
  gl::Object fbo;
};

FrameTargets makeFrameTargets(const GlContext& context, int width, int height) {
  const gl::Functions& gl = context.gl();
  const GLenum formats[kLayerCount] = {GL_RGBA32F, GL_R32F, GL_RGBA32F, GL_RGBA32F, GL_R32F};
  FrameTargets targets;
  for (int a = 0; a < kLayerCount + 1; ++a)
    targets.renderbuffers.emplace_back(gl, gl::ObjectKind::Renderbuffer);
  targets.fbo = gl::Object(gl, gl::ObjectKind::Framebuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, targets.fbo.id());
  for (int a = 0; a < kLayerCount + 1; ++a) {
    const GLuint buffer = targets.renderbuffers[std::size_t(a)].id();
    gl.BindRenderbuffer(GL_RENDERBUFFER, buffer);
    gl.RenderbufferStorage(GL_RENDERBUFFER, a < kLayerCount ? formats[a] : GL_DEPTH_COMPONENT32F,
                           width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER,
                               a < kLayerCount ? kAttachments[a] : GL_DEPTH_ATTACHMENT,
                               GL_RENDERBUFFER, buffer);
  }
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("main framebuffer is incomplete");
  }
  context.check("framebuffer setup");
  return targets;
}

// A planar mirror's reflected image (section 5.6): an RGBA32F texture the main pass reads at
// each of the mirror's pixels, and its own depth buffer.
struct MirrorTarget {
  std::uint32_t id = 0;  // the mirror's object id
  Vec4 plane{0.0};       // world space
  gl::Object texture, depth, fbo;
};

std::vector<MirrorTarget> makeMirrorTargets(const GlContext& context, const SceneDesc& scene,
                                            const std::vector<std::uint32_t>& mirrorIds, int width,
                                            int height) {
  const gl::Functions& gl = context.gl();
  std::vector<MirrorTarget> mirrors;
  for (std::uint32_t id : mirrorIds) {
    MirrorTarget& m = mirrors.emplace_back();
    m.id = id;
    m.plane = *planarMirrorPlane(scene, scene.objects[id - 1]);
    m.texture = gl::Object(gl, gl::ObjectKind::Texture);
    gl.BindTexture(GL_TEXTURE_2D, m.texture.id());
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    m.depth = gl::Object(gl, gl::ObjectKind::Renderbuffer);
    gl.BindRenderbuffer(GL_RENDERBUFFER, m.depth.id());
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    m.fbo = gl::Object(gl, gl::ObjectKind::Framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo.id());
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.texture.id(), 0);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth.id());
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("planar mirror framebuffer is incomplete");
    }
  }
  context.check("planar mirror setup");
  return mirrors;
}

// The draws of a frame with the main and background programs, set up once (lights, camera,
// shadow maps and environment on their units) for the pixel-centre pass and the multisampled
// one.
class ScenePasses {
 public:
  ScenePasses(const GlContext& context, const Programs& programs, const SceneDesc& scene,
              const SceneTextures& textures, const GpuTextures& gpuTextures,
              const GpuGeometry& geometry, const ShadowMaps& shadows, const Camera& camera)
      : gl_(context.gl()),
        programs_(programs),
        scene_(scene),
        textures_(textures),
        gpuTextures_(gpuTextures),
        geometry_(geometry),
        u_{gl_, programs.main.id()} {
    const gl::Functions& gl = gl_;
    const Uniforms& u = u_;
    const CubeMap* environment = textures.environment();
    gl.UseProgram(programs.main.id());
    u.i("uDirectionalShadows", kDirectionalShadowUnit);
    u.i("uCubeShadows", kCubeShadowUnit);
    gl.ActiveTexture(GLenum(GL_TEXTURE0 + kDirectionalShadowUnit));
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, shadows.directional.id());
    gl.ActiveTexture(GLenum(GL_TEXTURE0 + kCubeShadowUnit));
    gl.BindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, shadows.cube.id());
    u.i("uDirectionalTransmission", kDirectionalTransmissionUnit);
    u.i("uCubeTransmission", kCubeTransmissionUnit);
    gl.ActiveTexture(GLenum(GL_TEXTURE0 + kDirectionalTransmissionUnit));
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, shadows.directionalTransmission.id());
    gl.ActiveTexture(GLenum(GL_TEXTURE0 + kCubeTransmissionUnit));
    gl.BindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, shadows.cubeTransmission.id());
    u.i("uLightCount", int(scene.lights.size()));
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      const LightDesc& light = scene.lights[l];
      // Names built with snprintf: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
      auto name = [l](const char* base, const char* member = "") {
        char text[64];
        std::snprintf(text, sizeof text, "%s[%zu]%s", base, l, member);
        return std::string(text);
      };
      u.light(name("uLights"), shadingLight(light));
      u.i(name("uLightShadowLayer"), shadows.layer[l]);
      u.m4(name("uLightMatrix"), shadows.lightMatrix[l]);
      gl.Uniform2f(u.at(name("uLightNearFar")), float(shadows.lightNearFar[l].x),
                   float(shadows.lightNearFar[l].y));
    }
    u.i("uOrthographic", scene.camera.projection == Projection::Orthographic ? 1 : 0);
    u.v3("uAmbient", scene.ambient);
    u.i("uNormalizedLambert", scene.settings.lambert == LambertNormalization::Normalized ? 1 : 0);
    for (int k = 0; k < kMapCount; ++k) u.i(kMapSamplers[k], kFirstMapUnit + k);
    u.i("uEnvironment", kEnvironmentUnit);
    gl.ActiveTexture(GLenum(GL_TEXTURE0 + kEnvironmentUnit));
    gl.BindTexture(GL_TEXTURE_CUBE_MAP, gpuTextures.environment());
    u.i("uReflection", kReflectionUnit);
    if (environment) {
      u.m3("uWorldToEnvironment", Mat3(scene.environment->worldToEnvironment.matrix()));
      u.f("uEnvironmentIntensity", scene.environment->intensity);
    }
    context.check("lighting uniforms");

    cameraView(camera);
    // The full-screen triangle has no attributes.
    backgroundVao_ = gl::Object(gl, gl::ObjectKind::VertexArray);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Disable(GL_CULL_FACE);  // two-sided shading, as the ray tracer (cullFaces per material)
    gl.Viewport(0, 0, scene.film.width, scene.film.height);
  }

  // The camera's own view, for the main and multisampled passes; each planar mirror's
  // reflected image (`reflections`) is read at its pixels.
  void cameraView(const Camera& camera, const std::vector<MirrorTarget>* reflections = nullptr) {
    const Mat4 viewProjection = camera.projectionMatrix() * camera.viewMatrix();
    setView(viewProjection, glm::inverse(viewProjection), scene_.camera.eye, camera.back(), 0);
    reflections_.assign(scene_.objects.size() + 1, 0);
    if (reflections) {
      for (const MirrorTarget& m : *reflections) reflections_[m.id] = m.texture.id();
    }
  }

  // The scene reflected in planar mirror `id` (section 5.6) into its target (bound): the
  // background along the reflected directions and every other object, shaded as at max depth
  // 0 (mirrors in the mirror add nothing: one level of recursion).
  void mirrorPass(const MirrorView& view, std::uint32_t id) {
    setView(view.viewProjection, view.inverseViewProjection, view.eye, view.back, id);
    reflections_.assign(scene_.objects.size() + 1, 0);
    gl_.ActiveTexture(GLenum(GL_TEXTURE0 + kReflectionUnit));
    gl_.BindTexture(GL_TEXTURE_2D, 0);  // no mirror's image is read while one is drawn
    gl_.DrawBuffers(1, kAttachments);
    clear(1);
    background();
    if (view.objectsInView) objects();
  }

  // The first `buffers` draw buffers to the background colour (beauty) and the AOVs' empty
  // values (depth infinity, the rest zero), and the depth buffer to 1.
  void clear(int buffers) const {
    const Vec3& bg = scene_.settings.background;
    const float background[4] = {float(bg.x), float(bg.y), float(bg.z), 0.0f};
    const float inf[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
    const float zero[4] = {0, 0, 0, 0};
    const float one = 1.0f;
    gl_.ClearBufferfv(GL_COLOR, 0, background);
    if (buffers > 1) {
      gl_.ClearBufferfv(GL_COLOR, 1, inf);
      for (GLint b = 2; b < kLayerCount; ++b) gl_.ClearBufferfv(GL_COLOR, b, zero);
    }
    gl_.ClearBufferfv(GL_DEPTH, 0, &one);
  }

  // The environment behind the scene (depth test off: it neither tests nor writes depth).
  void background() const {
    if (!textures_.environment()) return;
    const GLuint program = programs_.background.id();
    gl_.UseProgram(program);
    const Uniforms b{gl_, program};
    b.i("uEnvironment", kEnvironmentUnit);
    b.m3("uWorldToEnvironment", Mat3(scene_.environment->worldToEnvironment.matrix()));
    b.f("uEnvironmentIntensity", scene_.environment->intensity);
    b.m4("uInverseViewProjection", inverseViewProjection_);
    gl_.Uniform2f(b.at("uViewport"), float(scene_.film.width), float(scene_.film.height));
    gl_.Disable(GL_DEPTH_TEST);
    gl_.BindVertexArray(backgroundVao_.id());
    gl_.DrawArrays(GL_TRIANGLES, 0, 3);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.UseProgram(programs_.main.id());
  }

  // Every object with its transform and material (but the mirror a reflected view is of):
  // the opaque and masked ones, then the blended ones back to front (docs/pipelines.md,
  // "Blended surfaces"), over the beauty only; with `aovs` (the draw buffers are the five
  // layers) the blended points of alpha >= kBlendSolidAlpha then write the AOVs.
  void objects(bool aovs = false) const {
    std::vector<const DrawItem*> blended;
    for (const DrawItem& item : geometry_.items) {
      if (item.id == mirror_) continue;
      if (scene_.materials[item.object->material].alphaMode == AlphaMode::Blend) {
        blended.push_back(&item);
        continue;
      }
      draw(item, 0);
    }
    gl_.Disable(GL_CULL_FACE);
    if (blended.empty()) return;
    // Back to front by the distance from the eye to the centre of each object's world bounds
    // (along the view direction for an orthographic camera); ties by object index.
    std::vector<std::pair<double, const DrawItem*>> order;
    for (const DrawItem* item : blended) {
      const Bounds3 b = item->mesh->bounds.transformed(item->object->objectToWorld);
      const Vec3 centre = 0.5 * (b.lower + b.upper);
      const double distance = scene_.camera.projection == Projection::Orthographic
                                  ? glm::dot(eye_ - centre, back_)
                                  : glm::length(centre - eye_);
      order.emplace_back(distance, item);
    }
    std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second->id < y.second->id;
    });
    // The beauty: depth-tested against the opaque surfaces, not writing depth, each object's
    // back faces then its front faces (a convex object composites as the tracer's rays cross
    // it: far side first).
    if (aovs) gl_.DrawBuffers(1, kAttachments);
    gl_.Enable(GL_BLEND);
    gl_.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);  // the over operator's sum
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.DepthMask(GL_FALSE);
    for (const auto& [distance, item] : order) {
      const bool doubleSided = scene_.materials[item->object->material].doubleSided;
      if (doubleSided) draw(*item, 1, GL_FRONT);  // culls the front faces: the back ones
      draw(*item, 1, GL_BACK);
    }
    gl_.DepthMask(GL_TRUE);
    gl_.Disable(GL_BLEND);
    if (aovs) {
      // The AOVs of the nearest blended point of alpha >= kBlendSolidAlpha in front of the
      // opaque surfaces, by the depth test: the tracer's rule (SampleResult).
      const GLenum layers[kLayerCount] = {GL_NONE, kAttachments[1], kAttachments[2],
                                          kAttachments[3], kAttachments[4]};
      gl_.DrawBuffers(kLayerCount, layers);
      for (const auto& [distance, item] : order) draw(*item, 2);
      gl_.DrawBuffers(kLayerCount, kAttachments);
    }
    gl_.Disable(GL_CULL_FACE);
  }

 private:
  // One object's draw: `blendPass` as the shader's uBlendPass; `cull` GL_FRONT or GL_BACK culls
  // those faces (the object's own winding), GL_NONE as its material says (cullFaces).
  void draw(const DrawItem& item, int blendPass, GLenum cull = GL_NONE) const {
    const MaterialDesc& m = scene_.materials[item.object->material];
    const Transform& toWorld = item.object->objectToWorld;
    u_.m4(ou_.model, toWorld.matrix());
    u_.m4(ou_.modelViewProjection, viewProjection_ * toWorld.matrix());
    u_.m3(ou_.normalMatrix, glm::transpose(Mat3(toWorld.inverse())));  // (section 4.5), in double
    u_.f(ou_.handedness, toWorld.flipsHandedness() ? -1.0 : 1.0);
    bindMaterial(m, textures_.material(item.object->material));
    u_.i(ou_.blendPass, blendPass);
    cullFaces(gl_, m, toWorld, mirror_ != 0);  // a reflected view flips the winding (5.6)
    if (cull != GL_NONE) {
      gl_.Enable(GL_CULL_FACE);
      gl_.CullFace(cull);
      gl_.FrontFace(toWorld.flipsHandedness() != (mirror_ != 0) ? GL_CW : GL_CCW);  // as cullFaces
    }
    const GLuint reflection = reflections_[item.id];
    u_.i(ou_.hasReflection, reflection != 0 ? 1 : 0);
    if (reflection != 0) {
      gl_.ActiveTexture(GLenum(GL_TEXTURE0 + kReflectionUnit));
      gl_.BindTexture(GL_TEXTURE_2D, reflection);
    }
    u_.f(ou_.objectId, double(item.id));  // exact in float up to 2^24
    gl_.BindVertexArray(item.mesh->vao.id());
    gl_.DrawElements(GL_TRIANGLES, item.mesh->indexCount, GL_UNSIGNED_INT, nullptr);
  }

  // The view the draws use: the camera's (mirror 0) or its reflection in mirror `mirror`.
  void setView(const Mat4& viewProjection, const Mat4& inverseViewProjection, const Vec3& eye,
               const Vec3& back, std::uint32_t mirror) {
    eye_ = eye;
    back_ = back;
    viewProjection_ = viewProjection;
    inverseViewProjection_ = inverseViewProjection;
    mirror_ = mirror;
    gl_.UseProgram(programs_.main.id());
    u_.v3("uEye", eye);
    u_.v3("uCameraBack", back);
    // Mirrors see the environment when the scene has one and recursion is on (max depth 0 is
    // the direct-lighting image, as the tracer's); in a reflected view they are at depth 0.
    u_.i("uReflectEnvironment",
         textures_.environment() && scene_.settings.maxDepth > 0 && mirror == 0 ? 1 : 0);
  }

  // A material's factors (the shared source's MaterialFactors) and maps on their units.
  void bindMaterial(const MaterialDesc& m, const MaterialTextures& t) const {
    const Uniforms& u = u_;
    const ObjectUniforms& ou = ou_;
    const brdf::MaterialFactors factors = shadingFactors(m);
    u.i(ou.brdfModel, factors.model);
    u.v3(ou.emission, factors.emission);
    u.v3(ou.diffuse, factors.diffuse);
    u.v3(ou.specular, factors.specular);
    u.f(ou.shininess, factors.shininess);
    u.f(ou.mx, factors.mx);
    u.f(ou.my, factors.my);
    u.f(ou.diffuseFraction, factors.k);
    u.f(ou.metallic, factors.metallic);
    u.f(ou.roughness, factors.roughness);
    u.f(ou.occlusionStrength, factors.occlusionStrength);
    u.f(ou.normalScale, m.normalScale);
    u.f(ou.bumpScale, m.bumpScale);
    u.v3(ou.mirror, m.mirror);
    u.i(ou.alphaMask, m.alphaMode == AlphaMode::Mask ? 1 : 0);
    u.f(ou.alpha, m.alpha);
    u.f(ou.alphaCutoff, m.alphaCutoff);
    const std::optional<TextureBinding>* bindings[kMapCount] = {
        &m.diffuseMap,   &m.glossMap,  &m.emissionMap, &m.roughnessMap,
        &m.occlusionMap, &m.normalMap, &m.heightMap};
    const std::shared_ptr<const MipChain>* chains[kMapCount] = {
        &t.diffuse, &t.gloss, &t.emission, &t.roughness, &t.occlusion, &t.normal, &t.height};
    for (int k = 0; k < kMapCount; ++k) {
      gl_.ActiveTexture(GLenum(GL_TEXTURE0 + kFirstMapUnit + k));
      const bool has = bool(*chains[k]);
      u.i(ou.hasMap[k], has ? 1 : 0);
      if (!has) {
        gl_.BindTexture(GL_TEXTURE_2D, gpuTextures_.placeholder());
        continue;
      }
      const TextureBinding& b = **bindings[k];
      bindMap(gl_, gpuTextures_.texture(*chains[k]), b);
      u.v2(ou.mapOffset[k], b.offset);
      u.f(ou.mapRotation[k], b.rotation);
      u.v2(ou.mapScale[k], b.scale);
    }
  }

  const gl::Functions& gl_;
  const Programs& programs_;
  const SceneDesc& scene_;
  const SceneTextures& textures_;
  const GpuTextures& gpuTextures_;
  const GpuGeometry& geometry_;
  const Uniforms u_;
  const ObjectUniforms ou_{u_};
  gl::Object backgroundVao_;
  Mat4 viewProjection_{1.0}, inverseViewProjection_{1.0};
  Vec3 eye_{0.0}, back_{0.0, 0.0, 1.0};  // the view's eye and its unit backward direction
  std::uint32_t mirror_ = 0;             // the mirror of a reflected view; 0: the camera's
  std::vector<GLuint> reflections_;      // by object id: its reflected image, or 0
};

// Every layer at pixel centres into the frame targets (bound).
void mainPass(const GlContext& context, const ScenePasses& passes) {
  context.gl().DrawBuffers(kLayerCount, kAttachments);
  passes.clear(kLayerCount);
  passes.background();
  passes.objects(true);
  context.check("main pass");
}

// Antialiasing: the beauty again into a multisampled buffer, resolved into the targets'
// beauty. The AOVs stay the single-sample, pixel-centre values. Returns the samples GL used.
int multisamplePass(const GlContext& context, const ScenePasses& passes,
                    const FrameTargets& targets, int samples, int width, int height) {
  const gl::Functions& gl = context.gl();
  const gl::Object msFbo(gl, gl::ObjectKind::Framebuffer);
  const gl::Object msBuffers[2] = {gl::Object(gl, gl::ObjectKind::Renderbuffer),
                                   gl::Object(gl, gl::ObjectKind::Renderbuffer)};
  gl.BindFramebuffer(GL_FRAMEBUFFER, msFbo.id());
  gl.BindRenderbuffer(GL_RENDERBUFFER, msBuffers[0].id());
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA32F, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             msBuffers[0].id());
  gl.BindRenderbuffer(GL_RENDERBUFFER, msBuffers[1].id());
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, width, height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                             msBuffers[1].id());
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("multisampled framebuffer is incomplete");
  }
  GLint used = 0;
  gl.GetIntegerv(GL_SAMPLES, &used);
  gl.DrawBuffers(1, kAttachments);
  passes.clear(1);
  passes.background();
  passes.objects();
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, msFbo.id());
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, targets.fbo.id());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.DrawBuffers(1, kAttachments);
  gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_FRAMEBUFFER, targets.fbo.id());
  context.check("multisample pass");
  return used;
}

void readLayer(const gl::Functions& gl, GLenum attachment, GLenum format, int components, int width,
               int height, std::vector<float>& out) {
  out.assign(std::size_t(width) * std::size_t(height) * std::size_t(components), 0.0f);
  gl.ReadBuffer(attachment);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, format, GL_FLOAT, out.data());
}

// The frame targets (bound) into a Frame, flipping rows: GL's row 0 is the bottom, the EXR's
// the top (docs/conventions.md, "Image rows").
Frame readBack(const GlContext& context, int width, int height) {
  const gl::Functions& gl = context.gl();
  Frame frame(width, height);
  std::vector<float> rgba, depth, normal, albedo, id;
  readLayer(gl, kAttachments[0], GL_RGBA, 4, width, height, rgba);
  readLayer(gl, kAttachments[1], GL_RED, 1, width, height, depth);
  readLayer(gl, kAttachments[2], GL_RGBA, 4, width, height, normal);
  readLayer(gl, kAttachments[3], GL_RGBA, 4, width, height, albedo);
  readLayer(gl, kAttachments[4], GL_RED, 1, width, height, id);
  context.check("read back");
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t src = std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x);
      const std::size_t dst = std::size_t(y) * std::size_t(width) + std::size_t(x);
      frame.rgba[dst] =
          Vec4f(rgba[4 * src], rgba[4 * src + 1], rgba[4 * src + 2], rgba[4 * src + 3]);
      frame.depth[dst] = depth[src];
      frame.normal[dst] = Vec3f(normal[4 * src], normal[4 * src + 1], normal[4 * src + 2]);
      frame.albedo[dst] = Vec3f(albedo[4 * src], albedo[4 * src + 1], albedo[4 * src + 2]);
      frame.objectId[dst] = std::uint32_t(std::lround(id[src]));
    }
  }
  return frame;
}

}  // namespace

int tessellationLevelFor(const SceneDesc& scene, const ObjectDesc& object,
                         const std::optional<int>& override) {
  if (override) return *override;
  return object.tessellationLevel.value_or(scene.settings.tessellationLevel);
}

RasterResult rasterScene(const SceneDesc& scene, const RasterOptions& options) {
  TextureLibrary library(options.strictTextures);
  const SceneTextures textures(scene, library);
  RasterResult result = rasterScene(scene, textures, options);
  const std::vector<std::string> loading = library.warnings();
  result.warnings.insert(result.warnings.begin(), loading.begin(), loading.end());
  return result;
}

RasterResult rasterScene(const SceneDesc& scene, const SceneTextures& textures,
                         const RasterOptions& options) {
  return raster_testing::rasterSceneWithMainFragment(scene, textures, options,
                                                     raster_shaders::kMainFragment);
}

RasterResult raster_testing::rasterSceneWithMainFragment(const SceneDesc& scene,
                                                         const SceneTextures& textures,
                                                         const RasterOptions& options,
                                                         const std::string& mainFragment) {
  RasterSession session(scene, textures, options, mainFragment);
  const auto start = std::chrono::steady_clock::now();
  RasterResult result;
  result.renderer = session.renderer();
  result.triangles = session.triangles();
  result.maxDepth =
      scene.settings.maxDepth > 0 && (scene.environment || session.reflectsPlanarMirrors()) ? 1 : 0;
  session.drawShadowMaps();
  result.samples = session.drawMain();
  result.frame = session.readBack();
  result.shadowTexelWidth = session.shadowTexelWidth();
  const RasterSession::SetupSeconds& setup = session.setupSeconds();
  result.renderSeconds =
      setup.programs + setup.upload +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point& start) {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start).count();
  start = now;
  return seconds;
}

}  // namespace

struct RasterSession::State {
  State(const SceneDesc& s, const SceneTextures& t, const RasterOptions& o)
      : scene(s),
        textures(t),
        options(o),
        camera(s.camera, s.film.width, s.film.height),
        mirrorIds(planarMirrorIds(s)) {}
  const SceneDesc& scene;
  const SceneTextures& textures;
  const RasterOptions options;
  const Camera camera;
  std::optional<GlContext> context;
  std::optional<Programs> programs;
  std::optional<GpuTextures> gpuTextures;
  GpuGeometry geometry;
  ShadowMaps shadows;
  // The planar mirrors, found once: the shader constants, the limits, the targets and the
  // result's depth all follow from them.
  const std::vector<std::uint32_t> mirrorIds;
  FrameTargets targets;
  std::vector<MirrorTarget> mirrors;
  SetupSeconds setup;
};

RasterSession::RasterSession(const SceneDesc& scene, const SceneTextures& textures,
                             const RasterOptions& options, const std::string& mainFragment) {
  const int width = scene.film.width, height = scene.film.height;
  checkOptions(scene, options);
  state_ = std::make_unique<State>(scene, textures, options);
  State& s = *state_;
  auto start = std::chrono::steady_clock::now();
  const GlContext& context = s.context.emplace(options.threads);
  checkLimits(context.limits(), width, height, options, s.mirrorIds.size());
  s.setup.context = secondsSince(start);
  s.programs.emplace(buildPrograms(context, sceneConstants(scene, textures, !s.mirrorIds.empty()),
                                   mainFragment, textures.environment() != nullptr,
                                   drawsTransmissionMaps(scene)));
  s.setup.programs = secondsSince(start);
  s.gpuTextures.emplace(context.gl(), scene, textures);
  context.check("texture upload");
  s.geometry = uploadGeometry(context.gl(), scene, options.tessellationLevel);
  context.check("geometry upload");
  s.shadows = allocateShadowMaps(context, scene, s.geometry, options.shadowMapSize);
  s.targets = makeFrameTargets(context, width, height);
  s.mirrors = makeMirrorTargets(context, scene, s.mirrorIds, width, height);
  s.setup.upload = secondsSince(start);
}

RasterSession::~RasterSession() = default;

const RasterSession::SetupSeconds& RasterSession::setupSeconds() const { return state_->setup; }
std::size_t RasterSession::triangles() const { return state_->geometry.triangles; }
std::size_t RasterSession::shadowPasses() const { return state_->shadows.passes.size(); }
const std::vector<double>& RasterSession::shadowTexelWidth() const {
  return state_->shadows.texelWidth;
}
std::string RasterSession::renderer() const { return state_->context->renderer(); }
bool RasterSession::reflectsPlanarMirrors() const { return !state_->mirrorIds.empty(); }

void RasterSession::drawShadowMaps() {
  const State& s = *state_;
  renderShadowMaps(*s.context, s.programs->shadow.id(), s.programs->transmission.id(), s.scene,
                   s.textures, *s.gpuTextures, s.geometry, s.shadows);
}

int RasterSession::drawMain() {
  const State& s = *state_;
  const GlContext& context = *s.context;
  const int width = s.scene.film.width, height = s.scene.film.height;
  ScenePasses passes(context, *s.programs, s.scene, s.textures, *s.gpuTextures, s.geometry,
                     s.shadows, s.camera);
  // Each planar mirror's reflected image first (a mirror seen edge-on has no pixels).
  for (const MirrorTarget& m : s.mirrors) {
    const std::optional<MirrorView> view = mirrorView(s.camera, m.plane);
    context.gl().BindFramebuffer(GL_FRAMEBUFFER, m.fbo.id());
    if (view) {
      passes.mirrorPass(*view, m.id);
    } else {
      context.gl().DrawBuffers(1, kAttachments);
      passes.clear(1);
    }
    context.check("planar mirror pass");
  }
  passes.cameraView(s.camera, &s.mirrors);
  context.gl().BindFramebuffer(GL_FRAMEBUFFER, s.targets.fbo.id());
  mainPass(context, passes);
  if (s.options.samples == 1) return 1;
  return multisamplePass(context, passes, s.targets, s.options.samples, width, height);
}

Frame RasterSession::readBack() const {
  return crossray::readBack(*state_->context, state_->scene.film.width, state_->scene.film.height);
}

void RasterSession::finish() const { state_->context->gl().Finish(); }

std::vector<float> evaluateGlslProbe(const std::string& body, int paramsPerCase,
                                     const std::vector<float>& params, int cases) {
  if (paramsPerCase < 1 || cases < 1 ||
      params.size() != std::size_t(paramsPerCase) * std::size_t(cases)) {
    throw InputError("GLSL probe: params must hold paramsPerCase x cases values");
  }
  GlContext context;
  const gl::Functions& gl = context.gl();
  const std::string fragment = fragmentSource(
      "uniform sampler2D uParams;\n"
      "layout(location = 0) out vec4 oResult;\n"
      "float param(int caseIndex, int i) { return texelFetch(uParams, ivec2(i, caseIndex), 0).r; "
      "}\n"
      "void main() {\n"
      "  int caseIndex = int(gl_FragCoord.x);\n"
      "  vec4 result = vec4(0.0);\n" +
      body +
      "\n"
      "  oResult = result;\n"
      "}\n");
  const gl::Object program =
      gl::Object::adopt(gl, gl::ObjectKind::Program,
                        context.buildProgram("brdf_probe", raster_shaders::kProbeVertex, fragment));
  const gl::Object texture(gl, gl::ObjectKind::Texture);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture.id());
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R32F, paramsPerCase, cases, 0, GL_RED, GL_FLOAT,
                params.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  const gl::Object fbo(gl, gl::ObjectKind::Framebuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  const gl::Object color(gl, gl::ObjectKind::Renderbuffer);
  gl.BindRenderbuffer(GL_RENDERBUFFER, color.id());
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, cases, 1);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color.id());
  const GLenum attachment = GL_COLOR_ATTACHMENT0;
  gl.DrawBuffers(1, &attachment);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("probe framebuffer is incomplete");
  }
  gl.UseProgram(program.id());
  gl.Uniform1i(gl.GetUniformLocation(program.id(), "uParams"), 0);
  const gl::Object vao(gl, gl::ObjectKind::VertexArray);
  gl.BindVertexArray(vao.id());
  gl.Viewport(0, 0, cases, 1);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  context.check("probe pass");
  std::vector<float> out;
  readLayer(gl, attachment, GL_RGBA, 4, cases, 1, out);
  context.check("probe read back");
  return out;
}

}  // namespace crossray
