#pragma once
// Internal to the raster library: one render's GL state, set up once and drawn any number of
// times. rasterScene sets one up and draws a single frame; the raster benchmark draws many, to
// tell the one-time costs (context, shader compile, uploads) from a frame's.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "raster/raster_render.hpp"

namespace crossray {

class RasterSession {
 public:
  // Makes the context (options.threads), builds the programs with `mainFragment` as the main
  // fragment shader's own code, uploads the textures and geometry, allocates the shadow maps
  // and the frame's targets. Throws as rasterScene; options are checked first.
  RasterSession(const SceneDesc& scene, const SceneTextures& textures, const RasterOptions& options,
                const std::string& mainFragment);
  ~RasterSession();
  RasterSession(const RasterSession&) = delete;
  RasterSession& operator=(const RasterSession&) = delete;

  // Wall time of each one-time step.
  struct SetupSeconds {
    double context = 0.0, programs = 0.0, upload = 0.0;
  };
  const SetupSeconds& setupSeconds() const;
  std::size_t triangles() const;     // drawn per pass
  std::size_t shadowPasses() const;  // depth passes per frame (one per map layer)
  std::string renderer() const;      // GL_RENDERER
  // Whether the frame reflects the scene in planar mirrors (max depth above 0 and a mirror).
  bool reflectsPlanarMirrors() const;
  // Per light: its shadow map's texel width (ShadowMaps::texelWidth).
  const std::vector<double>& shadowTexelWidth() const;

  // A frame is these three steps, in this order. drawMain returns the MSAA samples used.
  void drawShadowMaps();
  int drawMain();
  Frame readBack() const;
  // Waits until GL has executed every command given (to time the steps apart).
  void finish() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace crossray
