#pragma once
// The criteria of `crossray check` (docs/comparison.md, "crossray check") on a pair of frames
// of one scene, the ray tracer's and the rasterizer's, both in comparison mode:
//   1. pipeline agreement: the tracer has traced the very tessellation the rasterizer drew;
//   2. analytic agreement: the tracer's exact shapes against the rasterizer's tessellation at
//      increasing levels; the error must fall at the rate of a second-order approximation.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "frame/frame.hpp"
#include "scene/scene.hpp"

namespace crossray {

// Stage 1 criteria: over the pixels off silhouettes, the mean absolute error (RGB) below
// kStage1MeanRelative times the image's mean value, and at least kStage1WithinPercent % of
// them with every RGB channel within kStage1PixelTolerance. The mean leaves silhouettes out
// because a silhouette pixel may legitimately show the other object (llvmpipe snaps vertices
// to 1/256 pixel; the tracer intersects in float at the exact centre): a handful of them
// would outweigh the whole image's shading error.
inline constexpr double kStage1MeanRelative = 1e-4;
inline constexpr double kStage1PixelTolerance = 1e-3;
inline constexpr double kStage1WithinPercent = 99.5;
// Textured scenes: llvmpipe approximates the level of detail (7.20) it computes from exactly
// the derivatives the tracer computes (measured: lambda lower by up to 0.05), and the two
// levels' trilinear blend (7.21) differs where the texture changes between levels, i.e. where
// the image has detail. Each channel may therefore also differ by kTextureDetail times the
// image's local detail there: the largest difference of that channel to the 4 neighbours in
// the traced image. Measured over the textured scenes: 99.5 % of pixels need at most 0.06 of
// it, 99.9 % 0.14; 1/4 leaves room for other llvmpipe builds. The mean criterion then applies
// to what exceeds it. A pixel shifted by a pixel (a broken camera) differs by the whole local
// detail and still fails (docs/comparison.md).
inline constexpr double kTextureDetail = 0.25;
// Shadows (on by default): the tracer's shadow rays are exact, the raster path filters its
// shadow maps (raster/shadow_filter.hpp), so near a shadow edge a pixel's raster visibility
// of a light may lie anywhere between lit and shadowed. Within a pixel's shadow-edge radius
// (shadowEdgeRadius) each channel may therefore also differ by the range of the traced
// shadowed amount (the unshadowed minus the shadowed trace of the same tessellation) over the
// pixels within that radius: the light that edge takes away; elsewhere nothing is allowed.

// Stage 2: a second-order approximation's error falls 4x per doubling of the level once the
// facets are small against the scene's distances. Every judged step must fall by at least
// kStage2MinFall, and the finest judged step (the asymptotic rate) by kStage2MinRatio.
// Steps whose previous error is already below kStage2Floor times the image's mean are not
// judged: there the float rounding of the raster path (stage 1's residual) dominates.
inline constexpr double kStage2MinRatio = 3.0;
inline constexpr double kStage2MinFall = 1.5;
inline constexpr double kStage2Floor = 1e-4;
// Stage 1's residual (the same tessellation through both pipelines) is what stage 2's error
// falls to at fine levels; the rate is judged only while the error is over this many times it.
inline constexpr double kStage2Stage1Margin = 3.0;
// Stage 2 also judges every curved object on its own pixels, so that one object's fall cannot
// hide another's and a scene cannot pass with nothing judged: each object with at least
// kStage2MinObjectPixels compared pixels at every level must show kStage2MinJudgedSteps judged
// steps (its error above the floor) that pass, and at least one object must be that large.
// An object's asymptotic rate is the geometric mean of its finest kStage2ObjectFinestSteps
// judged steps: on a few hundred pixels a grazing highlight that moves between levels makes
// single steps alternate (measured on cook_torrance.yaml's edge-on torus: 6.3, 3.2, 7.9, 2.3,
// whose two-step means are 4.5, 5.0 and 4.3); first order still gives 2 on every step.
inline constexpr int kStage2MinJudgedSteps = 2;
inline constexpr int kStage2ObjectFinestSteps = 2;
inline constexpr std::uint64_t kStage2MinObjectPixels = 64;
// Textured curved objects (stage 2's textured series): a 1-sample image of a textured surface
// differs between the pipelines by texture filtering (llvmpipe's level-of-detail approximation,
// kTextureDetail), which does not fall with the level and is far over the tessellation error
// at pixel scale. Both pipelines therefore render the textured series at kStage2Supersampling x
// kStage2Supersampling samples per pixel (the film that many times larger: each sample's
// footprint, and the MIP level it selects, shrinks with it, so the box-filtered pixel tends to
// the texture's integral over the pixel) on the same regular grid, box-filtered to the check's
// size. Filtering differences then cover only the fraction of a pixel near the texture's
// detail (about 1 / kStage2Supersampling of it), while the tessellation error (the uv and the
// normal moved by O(h^2)) stays as it is, and the series is judged as the untextured one.
inline constexpr int kStage2Supersampling = 4;
// The textured series' floor: its steps are judged while the previous level's error E is over
// kStage2TexturedMargin times the pipelines' own mean difference d on one tessellation (the
// finest level, at those samples). That difference adds to the tessellation error instead of
// falling with it, so a second-order step from E falls to at most E / 4 + d: with E >= 12 d,
// that is E / 3 at most, and a judged step that misses kStage2MinRatio is the tessellation's
// own. (Measured at 160 x 120: d = 4.4e-5 on checker_plane.yaml's ball, whose step from
// level 32, 2.3e-4 = 5.3 d, falls only 2.4x.)
inline constexpr double kStage2TexturedMargin = 12.0;

struct Stage1Result {
  double imageMean = 0.0;
  double meanAbs = 0.0, meanRelative = 0.0;        // off silhouettes: the criterion
  double meanAbsAll = 0.0, meanRelativeAll = 0.0;  // every pixel: for information
  double meanDifferenceAll = 0.0;                  // every pixel, without the textured allowance
  // The same on stage 2's pixels (curved objects off silhouettes), less the shadow-edge
  // allowance (stage 2 compares without shadows): stage 2's floor.
  double meanDifferenceCurved = 0.0;
  std::uint64_t pixels = 0, silhouettePixels = 0, interiorPixels = 0, withinPixels = 0;
  std::uint64_t silhouetteOver = 0;  // silhouette pixels over the tolerance (information)
  double withinPercent = 100.0;
  double interiorMaxAbs = 0.0;
  int maxX = 0, maxY = 0;
  std::uint64_t nonFinite = 0;
  std::size_t triangles = 0;
  bool textured = false;               // the textured criteria (kTextureDetail) applied
  bool shadows = false;                // the shadow-edge allowance applied (shadowEdgeAllowance)
  int maxShadowRadius = 0;             // the largest shadow-edge radius, in pixels
  std::uint64_t shadowEdgePixels = 0;  // pixels given a shadow-edge allowance
  bool meanOk = false, pixelsOk = false, pass = false;
};

struct Stage2Level {
  int level = 0;
  std::size_t triangles = 0;
  std::uint64_t pixels = 0;  // compared: the same curved object in both, off silhouettes
  double meanAbs = 0.0, maxAbs = 0.0;
  double ratio = 0.0;  // previous meanAbs / this one; 0 for the first level
  bool judged = false, pass = true;
};

// A stage 2 verdict. NotJudged is not a pass: the object (or the scene) was not measured, e.g.
// too few of its pixels were compared; `check` exits with diff's warning code for it.
enum class Stage2Verdict { Pass, Failure, NotJudged };

// "pass", "failure" or "not judged" (the JSON's and the table's word). Inline: the command line
// reads the verdicts of the check library it loads as a module.
inline const char* stage2VerdictName(Stage2Verdict verdict) {
  switch (verdict) {
    case Stage2Verdict::Pass: return "pass";
    case Stage2Verdict::Failure: return "failure";
    case Stage2Verdict::NotJudged: return "not judged";
  }
  return "";
}

// One curved object's own series of stage 2 (its pixels only).
struct Stage2Object {
  std::uint32_t id = 0;  // object id (its position in the scene plus one)
  std::string name;
  std::vector<Stage2Level> levels;
  std::uint64_t fewestPixels = 0;  // the fewest compared pixels over the levels
  bool judgeable = false;          // fewestPixels >= kStage2MinObjectPixels
  int judgedSteps = 0;
  bool pass = true;  // not failed: verdict Pass or NotJudged (the JSON's pass: verdict Pass)
  Stage2Verdict verdict = Stage2Verdict::Pass;
  std::string reason;  // why it failed or was not judged; empty when it passed
};

struct Stage2Result {
  bool skipped = false;  // no curved analytic shape of this series in the scene
  // Samples per pixel along x and y of both pipelines' frames (1, or kStage2Supersampling for
  // the textured series), and the pipelines' own mean difference on one tessellation (the
  // finest level) on the series' pixels, which sets the floor.
  int supersampling = 1;
  double filterDifference = 0.0;
  double imageMean = 0.0;
  double floor = 0.0;                 // previous errors at or below it are not judged
  std::vector<Stage2Level> levels;    // every curved object's pixels together
  std::vector<Stage2Object> objects;  // each curved object in the image, by id
  bool judgedAnObject = false;        // at least one object was judgeable
  int judgedObjects = 0, notJudgedObjects = 0;
  std::uint64_t nonFinite = 0;
  // Failure when anything failed; else NotJudged when an object was not judged; else Pass.
  Stage2Verdict verdict = Stage2Verdict::Pass;
  bool pass = true;  // verdict == Pass
};

// A pixel is on a silhouette when its 3x3 neighbourhood (clipped at the image border) holds
// more than one object id in either frame. Both frames are the same full image.
std::vector<bool> silhouetteMask(const Frame& a, const Frame& b);

// The mean of the RGB channels over every pixel.
double meanValue(const Frame& frame);

// Objects whose tessellated surface depends on the level (meshes have no tessellation; flat
// shapes refine only their outline, on silhouettes; rectangles and triangles ignore the level):
// only their pixels measure the tessellation error. So are objects whose shading does not
// depend on the surface (a Blinn-Phong or Phong material with no diffuse and no specular
// colour: its emission alone, (7.22)): their error is the same at every level, as a disk's.
// `textured` selects the objects whose material has maps (stage 2's supersampled series,
// kStage2Supersampling) or those without (the 1-sample series): a textured object's 1-sample
// error is dominated by texture filtering, which would hide the rate stage 2 judges
// (docs/comparison.md). Indexed by object id (0: the background).
std::vector<bool> curvedObjects(const SceneDesc& scene, bool textured = false);

// The object id of a box-filtered pixel whose samples hit different objects: no object's, so
// the pixel and its neighbours are on a silhouette. The largest id a float id layer holds
// exactly (2^24 - 1), so that the kept frames can be written; a scene with that many objects
// cannot be rendered into one.
inline constexpr std::uint32_t kMixedObjectId = (1u << 24) - 1;

// `fine` (its film `k` times the size along x and y) box-filtered to k x k samples per pixel:
// the mean RGBA of each pixel's samples, their object id when they all agree, else
// kMixedObjectId. The other layers are left as a missed pixel's.
Frame boxDownsample(const Frame& fine, int k);

// Per pixel of `trace`, the radius in pixels of the window around it that holds every traced
// shadow edge its raster visibility may be filtered across: a closed-form bound of the
// penumbra that percentage-closer filtering creates, projected to the image. A point's
// filtered visibility of light i differs from the exact one only within h =
// kShadowPenumbraTexels texels of the occluder's edge in the map (raster/shadow_filter.hpp).
// A texel is tau_i wide across the light (`texelWidth[i]`, RasterResult::shadowTexelWidth:
// world units for a directional light, times the distance to the light for point and spot
// lights); on the receiver, whose unit normal N meets the direction L to the light at N.L, a
// width tau across the light spans at most tau / N.L along the surface; and a length s on the
// surface at P spans at most s |J| pixels, |J| the Frobenius norm of the Jacobian of P's pixel
// coordinates (5.52 or 5.58, then the viewport), which bounds its largest stretch. So the
// edge lies within rho = max_i h tau_i |J| / N.L pixels of the pixel (lights with N.L <= 0 add
// nothing to it in either pipeline and are left out), and the radius is max(1, ceil(rho)): the
// traced edge is only seen between two pixel centres, so it is at least the pixel's own
// neighbours. P is the traced hit (depth along the primary ray), N the traced normal; the
// radius is at most the image's larger side. 0 for background pixels.
std::vector<int> shadowEdgeRadius(const SceneDesc& scene, const Frame& trace,
                                  const std::vector<double>& texelWidth);

// Per pixel and channel, the shadow-edge allowance: the range (largest less smallest) of
// unshadowed - shadowed over the pixels within radius[i] (a square window, clipped at the
// border). Both frames trace the same tessellation, the second with shadows off.
std::vector<Vec3> shadowEdgeAllowance(const Frame& shadowed, const Frame& unshadowed,
                                      const std::vector<int>& radius);

// Stage 1 on the traced tessellation and the raster frame. textured: allow kTextureDetail
// times the local detail per channel (above). curved: curvedObjects, for the mean difference
// on their pixels. shadowAllowance (empty without shadows): shadowEdgeAllowance, added to
// what each channel may differ by. Leaves `triangles` and maxShadowRadius 0.
Stage1Result compareStage1(const Frame& trace, const Frame& raster, bool textured,
                           const std::vector<bool>& curved,
                           const std::vector<Vec3>& shadowAllowance = {});

// One level of stage 2: the exact shapes' frame against the raster frame at that level, over
// the pixels of the same curved object in both, off silhouettes. Counts the pixels skipped
// for a NaN or an infinity into `nonFinite`. With `byObject`, also each object's own row
// (indexed by object id, resized to curved.size()). Leaves level, triangles and the verdict
// unset.
Stage2Level compareStage2Level(const Frame& trace, const Frame& raster,
                               const std::vector<bool>& curved, std::uint64_t& nonFinite,
                               std::vector<Stage2Level>* byObject = nullptr);

// The verdict on one series (in increasing level, meanAbs filled) against `floor`: each
// step's ratio and whether it is judged and passes, and the asymptotic rate: the geometric
// mean ratio of the finest `finestSteps` judged steps must reach kStage2MinRatio (else the
// finest judged step fails). Returns the number of judged steps.
int judgeStage2Series(std::vector<Stage2Level>& levels, double floor, int finestSteps);

// The verdict on stage2.levels and on each of stage2.objects against stage2.floor
// (judgeStage2Series, and each object's judgeable, judgedSteps, verdict and reason). An object
// with fewer than kStage2MinObjectPixels pixels at a level is not judged; a judgeable one with
// fewer than kStage2MinJudgedSteps judged steps fails. stage2.verdict: Failure when the pooled
// series fails, an object fails or a pixel was NaN or Inf; else NotJudged when an object (or
// every object) was not judged; else Pass.
void judgeStage2(Stage2Result& stage2);

}  // namespace crossray
