#pragma once
// The scene in GL memory for the raster passes: one vertex array per distinct mesh (instances
// share it), one texture per distinct MIP chain, the environment's cube map; and the draw
// state the shadow and main passes share (texture units, face culling, a map's binding).
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "geometry/bounds.hpp"
#include "raster/gl_handles.hpp"
#include "scene/scene.hpp"
#include "scene/scene_textures.hpp"

namespace crossray {

// Texture units: 0 and 1 the shadow maps, then the seven material maps, then the environment,
// a planar mirror's reflected image and the two kinds of transmission map.
// Every sampler has its own unit at all times (GL refuses two sampler types on one unit),
// with a 1 x 1 placeholder bound where a material has no map.
constexpr GLint kDirectionalShadowUnit = 0;
constexpr GLint kCubeShadowUnit = 1;
constexpr GLint kFirstMapUnit = 2;
constexpr int kMapCount = 7;
constexpr GLint kEnvironmentUnit = kFirstMapUnit + kMapCount;
constexpr GLint kReflectionUnit = kEnvironmentUnit + 1;  // a planar mirror's reflected image
constexpr GLint kDirectionalTransmissionUnit = kReflectionUnit + 1;
constexpr GLint kCubeTransmissionUnit = kReflectionUnit + 2;

struct GpuMesh {
  gl::Object vao, vertexBuffer, indexBuffer;
  GLsizei indexCount = 0;
  Bounds3 bounds;  // object space
};

struct DrawItem {
  const GpuMesh* mesh;
  const ObjectDesc* object;
  std::uint32_t id;  // the object id AOV: scene index + 1
};

struct GpuGeometry {
  // One upload per distinct shape (and level) or mesh; instances share it.
  std::map<std::pair<const void*, int>, GpuMesh> meshes;
  std::vector<DrawItem> items;  // one per object, in scene order
  // Of every bounded object's mesh bounds in world space (an unbounded shape's drawn part is
  // the camera's, not the scene's: docs/pipelines.md).
  Bounds3 worldBounds;
  std::size_t triangles = 0;  // drawn per pass
};

// Tessellates each shape at its level (tessellationLevelFor with `levelOverride`) and uploads
// every distinct mesh. Throws InputError for a level below 1, more than kMaxRasterTriangles,
// or geometry beyond the memory budget.
GpuGeometry uploadGeometry(const gl::Functions& gl, const SceneDesc& scene,
                           const std::optional<int>& levelOverride);

// The textures the tracer samples (scene/scene_textures.hpp) as GL textures: one per distinct
// MIP chain of the scene's materials, a 1 x 1 white placeholder for the units of absent maps,
// and the environment's cube map (a white one without an environment).
class GpuTextures {
 public:
  GpuTextures(const gl::Functions& gl, const SceneDesc& scene, const SceneTextures& textures);
  GLuint texture(const std::shared_ptr<const MipChain>& chain) const {
    return textures_.at(chain.get()).id();
  }
  GLuint placeholder() const { return placeholder_.id(); }
  GLuint environment() const { return environment_.id(); }

 private:
  std::map<const MipChain*, gl::Object> textures_;
  gl::Object placeholder_, environment_;
};

// Binds `texture` to the active unit's 2D target with the binding's wrap modes (one image may
// be bound with different ones).
void bindMap(const gl::Functions& gl, GLuint texture, const TextureBinding& binding);

// Single-sided materials (glTF doubleSided false) lose their back faces: front faces are
// counter-clockwise (7.23), clockwise in window space under a mirroring model matrix or in a
// view `reflected` in a planar mirror (5.6); both together cancel.
void cullFaces(const gl::Functions& gl, const MaterialDesc& m, const Transform& toWorld,
               bool reflected = false);

}  // namespace crossray
