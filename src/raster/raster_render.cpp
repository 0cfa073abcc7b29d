#include "raster/raster_render.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/tangents.hpp"
#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "raster/gl_context.hpp"
#include "raster/gl_handles.hpp"
#include "raster/raster_shaders.hpp"
#include "raster/raster_testing.hpp"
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

// Vertex layout (floats): object-space position, normal, tangent with its handedness w
// (7.40), uv.
constexpr int kFloatsPerVertex = 12;
struct GpuMesh {
  gl::Object vao, vertexBuffer, indexBuffer;
  GLsizei indexCount = 0;
  Bounds3 bounds;
};

// Tangents by the rule both pipelines share (geometry/tangents.hpp): a smooth mesh's vertex
// tangents (its own, or the sums of its triangles' s directions), a faceted mesh's per-triangle
// ones; the shader orthogonalizes them with the shared TangentFrameX.
// Tangent handedness likewise (Listing 7.1 per vertex, or the triangle's own). Uvs: the
// mesh's; a faceted mesh without uvs gets its triangles' barycentric corners, the (w1, w2)
// the tracer reports there; a smooth one without uvs has none (0, 0).
std::vector<float> vertexData(const TriangleMesh& mesh, std::vector<std::uint32_t>& indices) {
  std::vector<float> data;
  const bool smooth = !mesh.normals.empty();
  const std::vector<Vec3> tangents =
      !smooth ? std::vector<Vec3>{} : (mesh.tangents.empty() ? vertexTangents(mesh) : mesh.tangents);
  const std::vector<double> signs =
      !smooth ? std::vector<double>{} : (mesh.tangentSigns.empty() ? vertexTangentSigns(mesh, tangents) : mesh.tangentSigns);
  auto push = [&](const Vec3& p, const Vec3& n, const Vec3& t, double sign, const Vec2& uv) {
    for (const Vec3& v : {p, n, t}) {
      data.push_back(float(v.x));
      data.push_back(float(v.y));
      data.push_back(float(v.z));
    }
    data.push_back(float(sign));
    data.push_back(float(uv.x));
    data.push_back(float(uv.y));
  };
  if (smooth) {
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      push(mesh.positions[i], mesh.normals[i], tangents[i], signs[i], mesh.uvs.empty() ? Vec2(0.0) : mesh.uvs[i]);
    }
    for (const auto& tri : mesh.triangles) indices.insert(indices.end(), tri.begin(), tri.end());
    return data;
  }
  // No vertex normals: the ray tracer shades with the face normal (6.52), so each triangle
  // gets its own three vertices.
  const Vec2 corners[3] = {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0)};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& [i0, i1, i2] = mesh.triangles[t];
    const Vec3 n = glm::cross(mesh.positions[i1] - mesh.positions[i0],
                              mesh.positions[i2] - mesh.positions[i0]);
    const Vec3 faceTangent = triangleTangent(mesh, t);
    const double sign = tangentSign(n, faceTangent, triangleUvDerivatives(mesh, t).dpdt);
    int corner = 0;
    for (std::uint32_t i : {i0, i1, i2}) {
      push(mesh.positions[i], n, faceTangent, sign, mesh.uvs.empty() ? corners[corner] : mesh.uvs[i]);
      ++corner;
      indices.push_back(std::uint32_t(indices.size()));
    }
  }
  return data;
}

GpuMesh upload(const gl::Functions& gl, const TriangleMesh& mesh) {
  GpuMesh g;
  std::vector<std::uint32_t> indices;
  const std::vector<float> data = vertexData(mesh, indices);
  g.bounds = mesh.bounds();
  g.indexCount = GLsizei(indices.size());
  g.vao = gl::Object(gl, gl::ObjectKind::VertexArray);
  gl.BindVertexArray(g.vao.id());
  g.vertexBuffer = gl::Object(gl, gl::ObjectKind::Buffer);
  gl.BindBuffer(GL_ARRAY_BUFFER, g.vertexBuffer.id());
  gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  g.indexBuffer = gl::Object(gl, gl::ObjectKind::Buffer);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indexBuffer.id());
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  // position 3, normal 3, tangent 4, uv 2 floats
  const GLint sizes[4] = {3, 3, 4, 2};
  std::uintptr_t offset = 0;
  for (GLuint a = 0; a < 4; ++a) {
    gl.VertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
    gl.EnableVertexAttribArray(a);
    offset += std::uintptr_t(sizes[a]) * sizeof(float);
  }
  gl.BindVertexArray(0);
  return g;
}

Mat4f toFloat(const Mat4& m) { return Mat4f(m); }

// Uniform setters by name on the current program (a missing name is -1, ignored by GL).
// Setters by location or by name (a location looked up each time).
struct Uniforms {
  const gl::Functions& gl;
  GLuint program;
  GLint at(const std::string& name) const { return gl.GetUniformLocation(program, name.c_str()); }
  void i(GLint at, int v) const { gl.Uniform1i(at, v); }
  void f(GLint at, double v) const { gl.Uniform1f(at, float(v)); }
  void v2(GLint at, const Vec2& v) const { gl.Uniform2f(at, float(v.x), float(v.y)); }
  void v3(GLint at, const Vec3& v) const { gl.Uniform3f(at, float(v.x), float(v.y), float(v.z)); }
  void m4(GLint at, const Mat4& m) const {
    const Mat4f f = toFloat(m);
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
};

struct DrawItem {
  const GpuMesh* mesh;
  const ObjectDesc* object;
  std::uint32_t id;
};

// The six cube faces in GL's order (+x, -x, +y, -y, +z, -z) with the up vectors that match
// the cube-map face selection and (s, t) orientation of the GL specification (8.13).
const std::array<std::pair<Vec3, Vec3>, 6> kCubeFaces = {{
    {{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}}, {{0, 1, 0}, {0, 0, 1}},
    {{0, -1, 0}, {0, 0, -1}}, {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}},
}};

// Texture units: 0 and 1 the shadow maps, then the seven material maps, then the environment.
// Every sampler has its own unit at all times (GL refuses two sampler types on one unit),
// with a 1 x 1 placeholder bound where a material has no map.
constexpr GLint kFirstMapUnit = 2;
constexpr int kMapCount = 7;
constexpr GLint kEnvironmentUnit = kFirstMapUnit + kMapCount;
const char* const kMapSamplers[kMapCount] = {"uDiffuseMap", "uGlossMap", "uEmissionMap", "uRoughnessMap",
                                             "uOcclusionMap", "uNormalMap", "uHeightMap"};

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
        normalScale(u.at("uNormalScale")),
        bumpScale(u.at("uBumpScale")),
        mirror(u.at("uMirror")),
        alphaMask(u.at("uAlphaMask")),
        alpha(u.at("uAlpha")),
        alphaCutoff(u.at("uAlphaCutoff")) {
    for (int map = 0; map < kMapCount; ++map) {
      hasMap[map] = u.at(indexed("uHasMap", map));
      mapOffset[map] = u.at(indexed("uMapOffset", map));
      mapRotation[map] = u.at(indexed("uMapRotation", map));
      mapScale[map] = u.at(indexed("uMapScale", map));
    }
  }
  GLint model, modelViewProjection, normalMatrix, handedness, objectId;
  GLint brdfModel, emission, diffuse, specular, shininess, mx, my, diffuseFraction, metallic, roughness;
  GLint normalScale, bumpScale, mirror, alphaMask, alpha, alphaCutoff;
  GLint hasMap[kMapCount], mapOffset[kMapCount], mapRotation[kMapCount], mapScale[kMapCount];
};

GLint glWrap(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat: return GL_REPEAT;
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

// Every level of a MIP chain as the tracer samples it, rows in file order (t = 0 first, C11).
void uploadLevels(const gl::Functions& gl, GLenum target, const MipChain& chain) {
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (int level = 0; level < chain.levelCount(); ++level) {
    gl.TexImage2D(target, level, GL_RGBA32F, chain.width(level), chain.height(level), 0, GL_RGBA, GL_FLOAT,
                  chain.texels(level).data());
  }
}

gl::Object uploadTexture(const gl::Functions& gl, const MipChain& chain) {
  gl::Object texture(gl, gl::ObjectKind::Texture);
  gl.BindTexture(GL_TEXTURE_2D, texture.id());
  uploadLevels(gl, GL_TEXTURE_2D, chain);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, chain.levelCount() - 1);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);  // (7.21)
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  return texture;
}

// The cube map's faces in GL order; seamless filtering stays off (GL's default), as the
// tracer clamps each face to its edge (texture/texture.hpp).
gl::Object uploadCubeMap(const gl::Functions& gl, const CubeMap& cube) {
  gl::Object texture(gl, gl::ObjectKind::Texture);
  gl.BindTexture(GL_TEXTURE_CUBE_MAP, texture.id());
  for (int face = 0; face < 6; ++face) {
    uploadLevels(gl, GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face), cube.face(face));
  }
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, cube.face(0).levelCount() - 1);
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

// Single-sided materials (glTF doubleSided false) lose their back faces: front faces are
// counter-clockwise (C7), clockwise in window space under a mirroring model matrix.
void cullFaces(const gl::Functions& gl, const MaterialDesc& m, const Transform& toWorld) {
  if (m.doubleSided) {
    gl.Disable(GL_CULL_FACE);
    return;
  }
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  gl.FrontFace(toWorld.flipsHandedness() ? GL_CW : GL_CCW);
}

void readLayer(const gl::Functions& gl, GLenum attachment, GLenum format, int components,
               int width, int height, std::vector<float>& out) {
  out.assign(std::size_t(width) * std::size_t(height) * std::size_t(components), 0.0f);
  gl.ReadBuffer(attachment);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, format, GL_FLOAT, out.data());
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
  result.warnings = library.warnings();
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
  const int width = scene.film.width, height = scene.film.height;
  if (options.tessellationLevel && (*options.tessellationLevel < 1 || *options.tessellationLevel > 256)) {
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
  const Camera camera(scene.camera, width, height);

  GlContext context(options.threads);
  const gl::Functions& gl = context.gl();
  const GlLimits& limits = context.limits();
  // OSMesa draws nothing, without an error, into buffers larger than its limits.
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
  const int requestedSamples = options.samples;
  if (requestedSamples > limits.maxSamples && requestedSamples > 1) {
    throw InputError("samples per pixel " + std::to_string(requestedSamples) +
                     " exceeds the driver's GL_MAX_SAMPLES " + std::to_string(limits.maxSamples));
  }

  // Per pixel and sample: the colour, depth and AOV attachments (56 bytes); per pixel the
  // resolved copy, the read-back frame, the output image and the writer's copy (48 each).
  checkMemoryBudget((56.0 * requestedSamples + 4.0 * 48.0) * double(width) * double(height),
                    "the " + std::to_string(width) + "x" + std::to_string(height) + " frame at " +
                        std::to_string(requestedSamples) + " samples (GL buffers, AOVs, output image)");

  const auto start = std::chrono::steady_clock::now();
  RasterResult result;
  result.renderer = context.renderer();

  const auto program = [&](const std::string& name, const char* vertex, const std::string& fragment) {
    return gl::Object::adopt(gl, gl::ObjectKind::Program,
                             context.buildProgram(name, vertex, fragmentSource(fragment)));
  };
  const gl::Object mainProgram = program("raster_main", raster_shaders::kMainVertex, mainFragment);
  const gl::Object shadowProgram =
      program("raster_shadow", raster_shaders::kShadowVertex, raster_shaders::kShadowFragment);

  // Textures: the MIP chains the tracer samples (scene/scene_textures.hpp), one GL texture
  // per distinct chain, and 1 x 1 white placeholders for the units of absent maps.
  std::map<const MipChain*, gl::Object> glTextures;
  auto textureFor = [&](const std::shared_ptr<const MipChain>& chain) {
    auto [it, inserted] = glTextures.try_emplace(chain.get());
    if (inserted) it->second = uploadTexture(gl, *chain);
    return it->second.id();
  };
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const MaterialTextures& t = textures.material(std::uint32_t(m));
    for (const auto& chain : {t.diffuse, t.gloss, t.emission, t.roughness, t.occlusion, t.normal, t.height}) {
      if (chain) textureFor(chain);
    }
  }
  const MipChain white = MipChain::build(1, 1, {1.0f, 1.0f, 1.0f, 1.0f});
  const gl::Object placeholder2D = uploadTexture(gl, white);
  const CubeMap* environment = textures.environment();
  const gl::Object environmentTexture =
      uploadCubeMap(gl, environment ? *environment : CubeMap({white, white, white, white, white, white}));
  const gl::Object backgroundProgram =
      environment
          ? program("raster_background", raster_shaders::kProbeVertex, raster_shaders::kBackgroundFragment)
          : gl::Object();
  context.check("texture upload");

  // Geometry: one upload per distinct shape (and level) or mesh; instances share it.
  std::map<std::pair<const void*, int>, GpuMesh> meshes;
  std::size_t uploadedTriangles = 0;
  double uploadedBytes = 0.0;
  std::vector<DrawItem> items;
  Bounds3 worldBounds;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& object = scene.objects[i];
    const void* key = object.shape ? static_cast<const void*>(object.shape.get())
                                   : static_cast<const void*>(object.mesh.get());
    const int level = object.shape ? tessellationLevelFor(scene, object, options.tessellationLevel) : 0;
    if (object.shape && level < 1) {
      throw InputError("object '" + object.name + "' (" + object.where.str() +
                       "): tessellation level " + std::to_string(level) + " is below 1");
    }
    auto [it, inserted] = meshes.try_emplace({key, level});
    if (inserted) {
      const TriangleMesh tessellated = object.shape ? object.shape->tessellate(level) : TriangleMesh{};
      const TriangleMesh& mesh = object.shape ? tessellated : *object.mesh;
      // Each distinct mesh is held in double precision (positions, normals, tangents, uvs:
      // 88 bytes a vertex) while its float copy (48) goes to GL; indices 12 bytes a triangle.
      uploadedTriangles += mesh.triangles.size();
      uploadedBytes += 136.0 * double(mesh.positions.size()) + 12.0 * double(mesh.triangles.size());
      if (uploadedTriangles > kMaxRasterTriangles) {
        throw InputError("object '" + object.name + "' (" + object.where.str() + ") brings the " +
                         "raster path to " + std::to_string(uploadedTriangles) + " triangles, more " +
                         "than its limit of " + std::to_string(kMaxRasterTriangles) +
                         " (lower the tessellation level)");
      }
      checkMemoryBudget(uploadedBytes, "the tessellated geometry up to object '" + object.name + "' (" +
                                           object.where.str() + ")");
      it->second = upload(gl, mesh);
    }
    items.push_back({&it->second, &object, std::uint32_t(i + 1)});
    result.triangles += std::size_t(it->second.indexCount / 3);
    const Bounds3& b = it->second.bounds;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? b.upper.x : b.lower.x, (c & 2) ? b.upper.y : b.lower.y,
                        (c & 4) ? b.upper.z : b.lower.z);
      worldBounds.extend(object.objectToWorld.point(corner));
    }
  }
  context.check("geometry upload");

  // Shadow maps (F84): directional lights in layers of a 2D array, point and spot lights in
  // a cube-map array (a spot light has no cone cutoff, E23: it lights a hemisphere).
  const bool shadows = scene.settings.shadows && !items.empty();
  const int mapSize = options.shadowMapSize;
  std::vector<int> shadowLayer(scene.lights.size(), -1);
  std::vector<Mat4> lightMatrix(scene.lights.size(), Mat4(1.0));
  std::vector<Vec2> lightNearFar(scene.lights.size(), Vec2(0.0));
  int directionalCount = 0, cubeCount = 0;
  if (shadows) {
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      shadowLayer[l] = scene.lights[l].type == LightType::Directional ? directionalCount++ : cubeCount++;
    }
  }
  const gl::Object shadowTextures[2] = {gl::Object(gl, gl::ObjectKind::Texture),
                                        gl::Object(gl, gl::ObjectKind::Texture)};
  auto setupDepthTexture = [&](GLenum target, GLuint texture, int layers, int size) {
    gl.BindTexture(target, texture);
    gl.TexImage3D(target, 0, GL_DEPTH_COMPONENT32F, size, size, layers, 0, GL_DEPTH_COMPONENT,
                  GL_FLOAT, nullptr);
    gl.TexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // one exact comparison
    gl.TexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);  // (F85)
    gl.TexParameteri(target, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  };
  // Unused samplers still need complete textures of their type: 1x1 placeholders.
  setupDepthTexture(GL_TEXTURE_2D_ARRAY, shadowTextures[0].id(), std::max(directionalCount, 1),
                    directionalCount > 0 ? mapSize : 1);
  setupDepthTexture(GL_TEXTURE_CUBE_MAP_ARRAY, shadowTextures[1].id(), 6 * std::max(cubeCount, 1),
                    cubeCount > 0 ? mapSize : 1);
  context.check("shadow-map allocation");

  const Vec3 center = worldBounds.empty() ? Vec3(0.0) : 0.5 * (worldBounds.lower + worldBounds.upper);
  const double radius =
      worldBounds.empty() ? 1.0 : std::max(0.5 * glm::length(worldBounds.upper - worldBounds.lower), 1e-6);
  if (directionalCount + cubeCount > 0) {
    const gl::Object shadowFbo(gl, gl::ObjectKind::Framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, shadowFbo.id());
    const GLenum none = GL_NONE;
    gl.DrawBuffers(1, &none);
    gl.ReadBuffer(GL_NONE);
    gl.UseProgram(shadowProgram.id());
    const Uniforms u{gl, shadowProgram.id()};
    u.i("uDiffuseMap", kFirstMapUnit);
    gl.Viewport(0, 0, mapSize, mapSize);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Enable(GL_POLYGON_OFFSET_FILL);
    gl.PolygonOffset(1.0f, 1.0f);  // (F86)
    auto renderLayer = [&](GLuint texture, int layer, const Mat4& lightProjection) {
      gl.FramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, texture, 0, layer);
      if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw RenderError("shadow-map framebuffer is incomplete");
      }
      const float one = 1.0f;
      gl.ClearBufferfv(GL_DEPTH, 0, &one);
      for (const DrawItem& item : items) {
        const MaterialDesc& m = scene.materials[item.object->material];
        u.m4("uModelLightProjection", lightProjection * item.object->objectToWorld.matrix());
        cullFaces(gl, m, item.object->objectToWorld);
        const std::shared_ptr<const MipChain>& diffuse = textures.material(item.object->material).diffuse;
        u.i("uAlphaMask", m.alphaMode == AlphaMode::Mask ? 1 : 0);
        u.f("uAlpha", m.alpha);
        u.f("uAlphaCutoff", m.alphaCutoff);
        u.i("uHasDiffuseMap", diffuse ? 1 : 0);
        gl.ActiveTexture(GLenum(GL_TEXTURE0 + kFirstMapUnit));
        gl.BindTexture(GL_TEXTURE_2D, diffuse ? textureFor(diffuse) : placeholder2D.id());
        if (diffuse) {
          const TextureBinding& b = *m.diffuseMap;
          gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(b.wrapS));
          gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(b.wrapT));
          gl.Uniform2f(u.at("uMapOffset"), float(b.offset.x), float(b.offset.y));
          u.f("uMapRotation", b.rotation);
          gl.Uniform2f(u.at("uMapScale"), float(b.scale.x), float(b.scale.y));
        }
        gl.BindVertexArray(item.mesh->vao.id());
        gl.DrawElements(GL_TRIANGLES, item.mesh->indexCount, GL_UNSIGNED_INT, nullptr);
      }
      gl.Disable(GL_CULL_FACE);
    };
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      const LightDesc& light = scene.lights[l];
      if (light.type == LightType::Directional) {
        // Light frame with -z along the light's direction; a box around the whole scene.
        const Vec3& dir = light.direction;  // unit (unitLightDirection)
        const Vec3 up = std::abs(dir.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
        const Mat4 view = glm::lookAt(center - 2.0 * radius * dir, center, up);
        const Mat4 projection = glm::ortho(-radius, radius, -radius, radius, radius, 3.0 * radius);
        const Mat4 viewport = glm::translate(Mat4(1.0), Vec3(0.5)) * glm::scale(Mat4(1.0), Vec3(0.5));
        lightMatrix[l] = viewport * projection * view;  // (F85) (10.2)
        renderLayer(shadowTextures[0].id(), shadowLayer[l], projection * view);
      } else {
        const double farthest = glm::length(glm::abs(light.position - center)) + radius;
        const double nearPlane = std::max(1e-4 * farthest, 1e-6);
        const double farPlane = farthest * 1.01;
        lightNearFar[l] = Vec2(nearPlane, farPlane);
        const Mat4 projection = glm::perspective(0.5 * kPi, 1.0, nearPlane, farPlane);  // (5.52)
        for (int face = 0; face < 6; ++face) {
          const Mat4 view = glm::lookAt(light.position, light.position + kCubeFaces[std::size_t(face)].first,
                                        kCubeFaces[std::size_t(face)].second);
          renderLayer(shadowTextures[1].id(), 6 * shadowLayer[l] + face, projection * view);
        }
      }
    }
    gl.Disable(GL_POLYGON_OFFSET_FILL);
    context.check("shadow-map pass");
  }

  // Main framebuffer: RGBA32F beauty and the AOVs as multiple render targets.
  const GLenum formats[5] = {GL_RGBA32F, GL_R32F, GL_RGBA32F, GL_RGBA32F, GL_R32F};
  const GLenum attachments[5] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                 GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4};
  std::vector<gl::Object> renderbuffers;
  for (int a = 0; a < 6; ++a) renderbuffers.emplace_back(gl, gl::ObjectKind::Renderbuffer);
  const gl::Object fbo(gl, gl::ObjectKind::Framebuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  for (int a = 0; a < 6; ++a) {
    gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffers[std::size_t(a)].id());
    gl.RenderbufferStorage(GL_RENDERBUFFER, a < 5 ? formats[a] : GL_DEPTH_COMPONENT32F, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, a < 5 ? attachments[a] : GL_DEPTH_ATTACHMENT,
                               GL_RENDERBUFFER, renderbuffers[std::size_t(a)].id());
  }
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("main framebuffer is incomplete");
  }
  context.check("framebuffer setup");

  gl.UseProgram(mainProgram.id());
  const Uniforms u{gl, mainProgram.id()};
  u.i("uDirectionalShadows", 0);
  u.i("uCubeShadows", 1);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, shadowTextures[0].id());
  gl.ActiveTexture(GL_TEXTURE1);
  gl.BindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, shadowTextures[1].id());
  u.i("uLightCount", int(scene.lights.size()));
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const LightDesc& light = scene.lights[l];
    // Names built with snprintf: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
    auto name = [l](const char* base, const char* member = "") {
      char text[64];
      std::snprintf(text, sizeof text, "%s[%zu]%s", base, l, member);
      return std::string(text);
    };
    const brdf::Light shaded = shadingLight(light);
    u.i(name("uLights", ".type"), shaded.type);
    u.v3(name("uLights", ".position"), shaded.position);
    u.v3(name("uLights", ".direction"), shaded.direction);
    u.v3(name("uLights", ".color"), shaded.color);
    u.v3(name("uLights", ".attenuation"), shaded.attenuation);
    u.f(name("uLights", ".spotExponent"), shaded.spotExponent);
    u.i(name("uLightShadowLayer"), shadowLayer[l]);
    u.m4(name("uLightMatrix"), lightMatrix[l]);
    gl.Uniform2f(u.at(name("uLightNearFar")), float(lightNearFar[l].x), float(lightNearFar[l].y));
  }
  u.v3("uEye", scene.camera.eye);
  u.i("uOrthographic", scene.camera.projection == Projection::Orthographic ? 1 : 0);
  u.v3("uCameraBack", camera.back());
  u.v3("uAmbient", scene.ambient);
  u.i("uNormalizedLambert", scene.settings.lambert == LambertNormalization::Normalized ? 1 : 0);
  for (int k = 0; k < kMapCount; ++k) u.i(kMapSamplers[k], kFirstMapUnit + k);
  u.i("uEnvironment", kEnvironmentUnit);
  gl.ActiveTexture(GLenum(GL_TEXTURE0 + kEnvironmentUnit));
  gl.BindTexture(GL_TEXTURE_CUBE_MAP, environmentTexture.id());
  // Mirrors see the environment when the scene has one and recursion is on (max depth 0 is
  // the direct-lighting image, as the tracer's).
  u.i("uReflectEnvironment", environment && scene.settings.maxDepth > 0 ? 1 : 0);
  if (environment) {
    u.m3("uWorldToEnvironment", Mat3(scene.environment->worldToEnvironment.matrix()));
    u.f("uEnvironmentIntensity", scene.environment->intensity);
  }
  context.check("lighting uniforms");

  const Mat4 viewProjection = camera.projectionMatrix() * camera.viewMatrix();
  // The full-screen triangle has no attributes.
  const gl::Object backgroundVao(gl, gl::ObjectKind::VertexArray);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Disable(GL_CULL_FACE);  // two-sided shading, as the ray tracer (cullFaces per material)
  gl.Viewport(0, 0, width, height);
  const ObjectUniforms ou(u);
  // A material's factors (the shared source's MaterialFactors) and maps on their units.
  auto bindMaterial = [&](const MaterialDesc& m, const MaterialTextures& t) {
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
    u.f(ou.normalScale, m.normalScale);
    u.f(ou.bumpScale, m.bumpScale);
    u.v3(ou.mirror, m.mirror);
    u.i(ou.alphaMask, m.alphaMode == AlphaMode::Mask ? 1 : 0);
    u.f(ou.alpha, m.alpha);
    u.f(ou.alphaCutoff, m.alphaCutoff);
    const std::optional<TextureBinding>* bindings[kMapCount] = {&m.diffuseMap, &m.glossMap, &m.emissionMap,
                                                                &m.roughnessMap, &m.occlusionMap, &m.normalMap,
                                                                &m.heightMap};
    const std::shared_ptr<const MipChain>* chains[kMapCount] = {&t.diffuse, &t.gloss, &t.emission, &t.roughness,
                                                                &t.occlusion, &t.normal, &t.height};
    for (int k = 0; k < kMapCount; ++k) {
      gl.ActiveTexture(GLenum(GL_TEXTURE0 + kFirstMapUnit + k));
      const bool has = bool(*chains[k]);
      u.i(ou.hasMap[k], has ? 1 : 0);
      if (!has) {
        gl.BindTexture(GL_TEXTURE_2D, placeholder2D.id());
        continue;
      }
      const TextureBinding& b = **bindings[k];
      gl.BindTexture(GL_TEXTURE_2D, textureFor(*chains[k]));
      // Wrap modes are the binding's (one image may be bound with different ones).
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(b.wrapS));
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(b.wrapT));
      u.v2(ou.mapOffset[k], b.offset);
      u.f(ou.mapRotation[k], b.rotation);
      u.v2(ou.mapScale[k], b.scale);
    }
  };
  auto drawScene = [&] {
    for (const DrawItem& item : items) {
      const MaterialDesc& m = scene.materials[item.object->material];
      const Transform& toWorld = item.object->objectToWorld;
      u.m4(ou.model, toWorld.matrix());
      u.m4(ou.modelViewProjection, viewProjection * toWorld.matrix());
      u.m3(ou.normalMatrix, glm::transpose(Mat3(toWorld.inverse())));  // (F16), in double
      u.f(ou.handedness, toWorld.flipsHandedness() ? -1.0 : 1.0);
      bindMaterial(m, textures.material(item.object->material));
      cullFaces(gl, m, toWorld);
      u.f(ou.objectId, double(item.id));  // exact in float up to 2^24
      gl.BindVertexArray(item.mesh->vao.id());
      gl.DrawElements(GL_TRIANGLES, item.mesh->indexCount, GL_UNSIGNED_INT, nullptr);
    }
    gl.Disable(GL_CULL_FACE);
  };
  auto clear = [&](int buffers) {
    const Vec3& bg = scene.settings.background;
    const float background[4] = {float(bg.x), float(bg.y), float(bg.z), 0.0f};
    const float inf[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
    const float zero[4] = {0, 0, 0, 0};
    const float one = 1.0f;
    gl.ClearBufferfv(GL_COLOR, 0, background);
    if (buffers > 1) {
      gl.ClearBufferfv(GL_COLOR, 1, inf);
      for (GLint b = 2; b < 5; ++b) gl.ClearBufferfv(GL_COLOR, b, zero);
    }
    gl.ClearBufferfv(GL_DEPTH, 0, &one);
  };
  // The environment behind the scene (depth test off: it neither tests nor writes depth).
  const Mat4 inverseViewProjection = glm::inverse(viewProjection);
  auto drawBackground = [&] {
    if (!environment) return;
    gl.UseProgram(backgroundProgram.id());
    const Uniforms b{gl, backgroundProgram.id()};
    b.i("uEnvironment", kEnvironmentUnit);
    b.m3("uWorldToEnvironment", Mat3(scene.environment->worldToEnvironment.matrix()));
    b.f("uEnvironmentIntensity", scene.environment->intensity);
    b.m4("uInverseViewProjection", inverseViewProjection);
    gl.Uniform2f(b.at("uViewport"), float(width), float(height));
    gl.Disable(GL_DEPTH_TEST);
    gl.BindVertexArray(backgroundVao.id());
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.Enable(GL_DEPTH_TEST);
    gl.UseProgram(mainProgram.id());
  };
  gl.DrawBuffers(5, attachments);
  clear(5);
  drawBackground();
  drawScene();
  context.check("main pass");

  // Antialiasing: the beauty again into a multisampled buffer, resolved into attachment 0.
  // The AOVs stay the single-sample, pixel-centre values.
  if (requestedSamples > 1) {
    const gl::Object msFbo(gl, gl::ObjectKind::Framebuffer);
    const gl::Object msBuffers[2] = {gl::Object(gl, gl::ObjectKind::Renderbuffer),
                                     gl::Object(gl, gl::ObjectKind::Renderbuffer)};
    gl.BindFramebuffer(GL_FRAMEBUFFER, msFbo.id());
    gl.BindRenderbuffer(GL_RENDERBUFFER, msBuffers[0].id());
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, requestedSamples, GL_RGBA32F, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msBuffers[0].id());
    gl.BindRenderbuffer(GL_RENDERBUFFER, msBuffers[1].id());
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, requestedSamples, GL_DEPTH_COMPONENT32F,
                                      width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msBuffers[1].id());
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("multisampled framebuffer is incomplete");
    }
    GLint samples = 0;
    gl.GetIntegerv(GL_SAMPLES, &samples);
    result.samples = samples;
    gl.DrawBuffers(1, attachments);
    clear(1);
    drawBackground();
    drawScene();
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, msFbo.id());
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo.id());
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.DrawBuffers(1, attachments);
    gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    context.check("multisample pass");
  }

  // Read back, flipping rows: GL's row 0 is the bottom, the EXR's the top (C4).
  result.frame = Frame(width, height);
  Frame& frame = result.frame;
  std::vector<float> rgba, depth, normal, albedo, id;
  readLayer(gl, attachments[0], GL_RGBA, 4, width, height, rgba);
  readLayer(gl, attachments[1], GL_RED, 1, width, height, depth);
  readLayer(gl, attachments[2], GL_RGBA, 4, width, height, normal);
  readLayer(gl, attachments[3], GL_RGBA, 4, width, height, albedo);
  readLayer(gl, attachments[4], GL_RED, 1, width, height, id);
  context.check("read back");
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t src = std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x);
      const std::size_t dst = std::size_t(y) * std::size_t(width) + std::size_t(x);
      frame.rgba[dst] = Vec4f(rgba[4 * src], rgba[4 * src + 1], rgba[4 * src + 2], rgba[4 * src + 3]);
      frame.depth[dst] = depth[src];
      frame.normal[dst] = Vec3f(normal[4 * src], normal[4 * src + 1], normal[4 * src + 2]);
      frame.albedo[dst] = Vec3f(albedo[4 * src], albedo[4 * src + 1], albedo[4 * src + 2]);
      frame.objectId[dst] = std::uint32_t(std::lround(id[src]));
    }
  }

  result.renderSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<float> evaluateGlslProbe(const std::string& body, int paramsPerCase,
                                     const std::vector<float>& params, int cases) {
  if (paramsPerCase < 1 || cases < 1 || params.size() != std::size_t(paramsPerCase) * std::size_t(cases)) {
    throw InputError("GLSL probe: params must hold paramsPerCase x cases values");
  }
  GlContext context;
  const gl::Functions& gl = context.gl();
  const std::string fragment = fragmentSource(
      "uniform sampler2D uParams;\n"
      "layout(location = 0) out vec4 oResult;\n"
      "float param(int caseIndex, int i) { return texelFetch(uParams, ivec2(i, caseIndex), 0).r; }\n"
      "void main() {\n"
      "  int caseIndex = int(gl_FragCoord.x);\n"
      "  vec4 result = vec4(0.0);\n" + body + "\n"
      "  oResult = result;\n"
      "}\n");
  const gl::Object program = gl::Object::adopt(
      gl, gl::ObjectKind::Program, context.buildProgram("brdf_probe", raster_shaders::kProbeVertex, fragment));
  const gl::Object texture(gl, gl::ObjectKind::Texture);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture.id());
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R32F, paramsPerCase, cases, 0, GL_RED, GL_FLOAT, params.data());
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
