#pragma once
// The raster path's shadow filter, percentage-closer filtering (PCF): a shadow-map lookup is
// the mean of a kShadowPcfKernel x kShadowPcfKernel grid of comparisons one texel apart,
// centred on the point's own map position, each a hardware bilinear comparison (GL_LINEAR with
// GL_COMPARE_REF_TO_TEXTURE: the bilinear weights of the four nearest texels' 0/1 results,
// GL 4.5 section 8.23.1). Across a straight occluder edge along a texel axis the visibility
// is a linear ramp kShadowPcfKernel texels wide (the k shifted one-texel ramps of bilinear
// filtering abut), centred on a texel boundary: the occluder's edge as rasterized into the
// map, within half a texel of the true one. The filter reads kShadowPcfKernel + 1 texels per
// side. `check` derives its shadow-edge allowance from these numbers (check/criteria.hpp).
namespace crossray {

inline constexpr int kShadowPcfKernel = 3;

// How far from the true edge a point's filtered visibility can differ from the exact one, in
// texels: half the ramp plus the half texel of the occluder's rasterization.
inline constexpr double kShadowPenumbraTexels = 0.5 * double(kShadowPcfKernel + 1);

// glPolygonOffset's slope factor (§10.2.3): the texels the filter reads lie up to
// (kShadowPcfKernel + 1) / 2 texels from the point along each axis, so on a planar receiver
// their depths differ from the point's by up to kShadowPcfKernel + 1 times the largest depth
// slope per texel; the offset covers that, so a lit plane does not shadow itself.
inline constexpr float kShadowOffsetFactor = float(kShadowPcfKernel + 1);

// Curved receivers: where a convex surface's slope vanishes (a sphere's top under its light)
// the polygon offset does too, and the taps a texel or two away see the surface a little
// nearer the light. Every comparison is therefore also made kShadowTexelBias texel widths
// nearer the light (a world distance), which covers a sphere's rise over the filter's reach
// while its radius exceeds about 4 texels.
inline constexpr float kShadowTexelBias = 1.0f;

}  // namespace crossray
