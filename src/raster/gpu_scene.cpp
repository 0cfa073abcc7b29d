#include "raster/gpu_scene.hpp"

#include <string>

#include "geometry/tangents.hpp"
#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "raster/raster_render.hpp"
#include "scene/raster_tessellation.hpp"

namespace crossray {

namespace {

// Vertex layout (floats): object-space position, normal, tangent with its handedness w
// (7.40), uv.
constexpr int kFloatsPerVertex = 12;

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
      !smooth ? std::vector<Vec3>{}
              : (mesh.tangents.empty() ? vertexTangents(mesh) : mesh.tangents);
  const std::vector<double> signs =
      !smooth
          ? std::vector<double>{}
          : (mesh.tangentSigns.empty() ? vertexTangentSigns(mesh, tangents) : mesh.tangentSigns);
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
      push(mesh.positions[i], mesh.normals[i], tangents[i], signs[i],
           mesh.uvs.empty() ? Vec2(0.0) : mesh.uvs[i]);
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
      push(mesh.positions[i], n, faceTangent, sign,
           mesh.uvs.empty() ? corners[corner] : mesh.uvs[i]);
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
  gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
                GL_STATIC_DRAW);
  g.indexBuffer = gl::Object(gl, gl::ObjectKind::Buffer);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indexBuffer.id());
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  // position 3, normal 3, tangent 4, uv 2 floats
  const GLint sizes[4] = {3, 3, 4, 2};
  std::uintptr_t offset = 0;
  for (GLuint a = 0; a < 4; ++a) {
    gl.VertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<const void*>(offset));
    gl.EnableVertexAttribArray(a);
    offset += std::uintptr_t(sizes[a]) * sizeof(float);
  }
  gl.BindVertexArray(0);
  return g;
}

GLint glWrap(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat: return GL_REPEAT;
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

// Every level of a MIP chain as the tracer samples it, rows in file order (t = 0 first,
// docs/textures.md).
void uploadLevels(const gl::Functions& gl, GLenum target, const MipChain& chain) {
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (int level = 0; level < chain.levelCount(); ++level) {
    gl.TexImage2D(target, level, GL_RGBA32F, chain.width(level), chain.height(level), 0, GL_RGBA,
                  GL_FLOAT, chain.texels(level).data());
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

}  // namespace

GpuGeometry uploadGeometry(const gl::Functions& gl, const SceneDesc& scene,
                           const std::optional<int>& levelOverride) {
  GpuGeometry geometry;
  std::size_t uploadedTriangles = 0;
  double uploadedBytes = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& object = scene.objects[i];
    // An unbounded shape's mesh depends on its placement (rasterTessellation): one per object.
    const bool unbounded = object.shape && !object.shape->isBounded();
    const void* key = unbounded      ? static_cast<const void*>(&object)
                      : object.shape ? static_cast<const void*>(object.shape.get())
                                     : static_cast<const void*>(object.mesh.get());
    const int level = object.shape ? tessellationLevelFor(scene, object, levelOverride) : 0;
    if (object.shape && level < 1) {
      throw InputError("object '" + object.name + "' (" + object.where.str() +
                       "): tessellation level " + std::to_string(level) + " is below 1");
    }
    auto [it, inserted] = geometry.meshes.try_emplace({key, level});
    if (inserted) {
      const TriangleMesh tessellated =
          object.shape ? rasterTessellation(scene, object, level) : TriangleMesh{};
      const TriangleMesh& mesh = object.shape ? tessellated : *object.mesh;
      // Each distinct mesh is held in double precision (positions, normals, tangents, uvs:
      // 88 bytes a vertex) while its float copy (48) goes to GL; indices 12 bytes a triangle.
      uploadedTriangles += mesh.triangles.size();
      uploadedBytes += 136.0 * double(mesh.positions.size()) + 12.0 * double(mesh.triangles.size());
      if (uploadedTriangles > kMaxRasterTriangles) {
        throw InputError("object '" + object.name + "' (" + object.where.str() + ") brings the " +
                         "raster path to " + std::to_string(uploadedTriangles) +
                         " triangles, more " + "than its limit of " +
                         std::to_string(kMaxRasterTriangles) + " (lower the tessellation level)");
      }
      checkMemoryBudget(uploadedBytes, "the tessellated geometry up to object '" + object.name +
                                           "' (" + object.where.str() + ")");
      it->second = upload(gl, mesh);
    }
    geometry.items.push_back({&it->second, &object, std::uint32_t(i + 1)});
    geometry.triangles += std::size_t(it->second.indexCount / 3);
    if (unbounded) continue;  // the view's part of an endless shape: no bounds of the scene
    const Bounds3& b = it->second.bounds;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? b.upper.x : b.lower.x, (c & 2) ? b.upper.y : b.lower.y,
                        (c & 4) ? b.upper.z : b.lower.z);
      geometry.worldBounds.extend(object.objectToWorld.point(corner));
    }
  }
  return geometry;
}

GpuTextures::GpuTextures(const gl::Functions& gl, const SceneDesc& scene,
                         const SceneTextures& textures) {
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const MaterialTextures& t = textures.material(std::uint32_t(m));
    for (const auto& chain :
         {t.diffuse, t.gloss, t.emission, t.roughness, t.occlusion, t.normal, t.height}) {
      if (!chain) continue;
      auto [it, inserted] = textures_.try_emplace(chain.get());
      if (inserted) it->second = uploadTexture(gl, *chain);
    }
  }
  const MipChain white = MipChain::build(1, 1, {1.0f, 1.0f, 1.0f, 1.0f});
  placeholder_ = uploadTexture(gl, white);
  const CubeMap* environment = textures.environment();
  environment_ = uploadCubeMap(
      gl, environment ? *environment : CubeMap({white, white, white, white, white, white}));
}

void bindMap(const gl::Functions& gl, GLuint texture, const TextureBinding& binding) {
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(binding.wrapS));
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(binding.wrapT));
}

void cullFaces(const gl::Functions& gl, const MaterialDesc& m, const Transform& toWorld,
               bool reflected) {
  if (m.doubleSided) {
    gl.Disable(GL_CULL_FACE);
    return;
  }
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  gl.FrontFace(toWorld.flipsHandedness() != reflected ? GL_CW : GL_CCW);
}

}  // namespace crossray
