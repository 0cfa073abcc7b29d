#pragma once
// Shadow maps (§10.2.1): directional lights in layers of a 2D depth array, point and spot lights
// in a cube-map depth array (a spot light has no cone cutoff in (7.4): it lights a hemisphere;
// spots with a cone share that path).
// The main fragment shader compares against them (§10.2.2) instead of tracing shadow rays,
// filtered as raster/shadow_filter.hpp says.
// With render.transmissive_shadows: filtered and transmissive casters (transmission > 0), the
// depth maps hold the opaque casters only and each layer (cube face) has a transmission map
// beside it: RGBA32F, rgb the product of transmission x (1 - F) (7.68) over the transmissive
// surfaces in front of the first opaque caster, alpha the nearest of their depths in the
// depth map's metric (docs/pipelines.md, "Shadows through glass").
#include <cstddef>
#include <vector>

#include "raster/gl_context.hpp"
#include "raster/gl_handles.hpp"
#include "raster/gpu_scene.hpp"
#include "raster/shadow_filter.hpp"

namespace crossray {

// Whether the raster path draws transmission maps for `scene`: shadows on, filtered
// transmissive shadows, and an object whose material transmits.
bool drawsTransmissionMaps(const SceneDesc& scene);

struct ShadowMaps {
  // GL_TEXTURE_2D_ARRAY and GL_TEXTURE_CUBE_MAP_ARRAY of depth; 1 x 1 placeholders when no
  // light of the kind casts shadows (unused samplers still need complete textures).
  gl::Object directional, cube;
  // The transmission maps beside them, the same sizes and layers (RGBA32F, GL_NEAREST); 1 x 1
  // placeholders without them (`transmission` false).
  gl::Object directionalTransmission, cubeTransmission;
  bool transmission = false;
  std::vector<int> layer;          // per light: its layer (cube) in its array; -1 without shadows
  std::vector<Mat4> lightMatrix;   // per directional light: world to shadow-map coordinates
  std::vector<Vec2> lightNearFar;  // per point and spot light: its cube's near and far planes
  // Per light: a texel's width across the light's direction; directional lights in world
  // units (the box's side over mapSize), point and spot lights per unit distance from the
  // light (a face spans 90 degrees: 2 / mapSize at the face's centre, less off it); 0 without
  // shadows.
  std::vector<double> texelWidth;
  // The depth passes of a frame: one per directional light, six per point and spot light,
  // each followed by its transmission pass when there are transmission maps.
  struct Pass {
    GLuint texture;
    GLuint transmissionTexture;  // the layer's transmission map
    int layer;
    std::size_t light;     // index into the scene's lights
    Mat4 lightProjection;  // world to the layer's clip space
  };
  std::vector<Pass> passes;
  int mapSize = 1;
};

// Allocates the maps (the layers of every light when the scene has shadows and objects) and
// sets up their passes; `mapSize` is the side of each map and cube face.
ShadowMaps allocateShadowMaps(const GlContext& context, const SceneDesc& scene,
                              const GpuGeometry& geometry, int mapSize);

// Renders every pass of `maps` with `program` (raster_shaders::kShadowVertex and
// kShadowFragment: depth only, alpha-masked texels discarded) and, with transmission maps,
// each layer's transmissive casters with `transmissionProgram` (kTransmissionVertex and
// kTransmissionFragment); once per frame.
void renderShadowMaps(const GlContext& context, GLuint program, GLuint transmissionProgram,
                      const SceneDesc& scene, const SceneTextures& textures,
                      const GpuTextures& gpuTextures, const GpuGeometry& geometry,
                      const ShadowMaps& maps);

}  // namespace crossray
