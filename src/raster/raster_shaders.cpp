#include "raster/raster_shaders.hpp"

namespace crossray::raster_shaders {

const char* const kMainVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aTangent;  // xyz the s direction, w the handedness (7.40)
layout(location = 3) in vec2 aTexCoord;
uniform mat4 uModel;
uniform mat4 uModelViewProjection;  // product formed in double on the CPU
uniform mat3 uNormalMatrix;         // inverse transpose of the model matrix (4.30-4.31)
uniform float uHandedness;          // -1 when the model matrix mirrors, else 1
out vec3 vWorld;
out vec3 vNormal;
out vec3 vTangent;
out float vTangentSign;
out vec2 vTexCoord;
void main() {
  vWorld = (uModel * vec4(aPosition, 1.0)).xyz;
  vNormal = uNormalMatrix * aNormal;
  vTangent = mat3(uModel) * aTangent.xyz;  // tangents transform as directions
  vTangentSign = uHandedness * aTangent.w;  // a mirror flips the frame, as in the ray tracer
  vTexCoord = aTexCoord;
  gl_Position = uModelViewProjection * vec4(aPosition, 1.0);
}
)";

const char* const kFragmentCommon = R"(
// The base-colour map's alpha for the alpha mask: level 0, bilinear, 1 without the map (the
// tracer's alphaAdmits reads the same texel).
float maskTexelAlpha(bool hasMap, sampler2D map, vec2 uv, vec2 offset, float rotation, vec2 scale) {
  return hasMap ? textureLod(map, TexCoord_Transform(uv, offset, rotation, scale), 0.0).a : 1.0;
}
)";

const char* const kMainFragment = R"(
uniform int uLightCount;
uniform Light uLights[kMaxLights];  // the shared source's lights (shading/lights.glsl)
uniform int uLightShadowLayer[kMaxLights];  // -1: no shadow map
uniform mat4 uLightMatrix[kMaxLights];      // directional: world -> <s, t, p> (10.2)
uniform vec2 uLightNearFar[kMaxLights];     // point/spot: the cube faces' frustum
uniform sampler2DArrayShadow uDirectionalShadows;
uniform samplerCubeArrayShadow uCubeShadows;
// The transmission maps beside them (kSceneTransmissionMaps: filtered transmissive shadows).
uniform sampler2DArray uDirectionalTransmission;
uniform samplerCubeArray uCubeTransmission;

uniform vec3 uEye;
uniform bool uOrthographic;
uniform vec3 uCameraBack;
uniform vec3 uAmbient;
uniform bool uNormalizedLambert;

uniform MaterialFactors uMaterial;  // the shared source's (shading/materials.glsl)
uniform float uObjectId;

// Maps (texture/texture.hpp: the MIP chains the ray tracer samples, uploaded level by level,
// LINEAR_MIPMAP_LINEAR), in the order kMap* below; each with its uv transform.
const int kMapDiffuse = 0;
const int kMapGloss = 1;
const int kMapEmission = 2;
const int kMapRoughness = 3;
const int kMapOcclusion = 4;
const int kMapNormal = 5;
const int kMapHeight = 6;
uniform bool uHasMap[7];
uniform vec2 uMapOffset[7];
uniform float uMapRotation[7];
uniform vec2 uMapScale[7];
uniform sampler2D uDiffuseMap;
uniform sampler2D uGlossMap;
uniform sampler2D uEmissionMap;
uniform sampler2D uRoughnessMap;
uniform sampler2D uOcclusionMap;
uniform sampler2D uNormalMap;
uniform sampler2D uHeightMap;
uniform float uNormalScale;
uniform float uBumpScale;
// Alpha mask (glTF MASK): the diffuse map's alpha at level 0 times uAlpha against the cutoff,
// as the tracer's alphaAdmits reads it.
uniform bool uAlphaMask;
uniform float uAlpha;
uniform float uAlphaCutoff;
// alphaMode BLEND (docs/pipelines.md, "Blended surfaces"): 0 not blended; 1 the beauty pass
// (oColor's alpha is the point's alpha, blended SRC_ALPHA / ONE_MINUS_SRC_ALPHA); 2 the AOV pass
// (points of alpha below kBlendSolidAlpha are not drawn).
uniform int uBlendPass;

// The environment (Table 7.1) as mirrors see it, when the scene has one and reflections are on.
uniform bool uReflectEnvironment;
uniform samplerCube uEnvironment;
uniform mat3 uWorldToEnvironment;
uniform float uEnvironmentIntensity;
uniform vec3 uMirror;
// A planar mirror's reflected image (section 5.6), drawn before this pass with the same
// viewport: its texel at this pixel is what the mirror's one bounce sees.
uniform bool uHasReflection;
uniform sampler2D uReflection;

in vec3 vWorld;
in vec3 vNormal;
in vec3 vTangent;
in float vTangentSign;
in vec2 vTexCoord;
layout(location = 0) out vec4 oColor;
layout(location = 1) out float oDepth;
layout(location = 2) out vec4 oNormal;
layout(location = 3) out vec4 oAlbedo;
layout(location = 4) out float oId;

// Filtered transmissive shadows (raster/shadow_maps.hpp): the kShadowPcfKernel^2 taps of the
// depth filter, each a bilinear blend of its four nearest transmission texels' values (the
// texel's rgb where the receiver's biased depth lies beyond the texel's nearest transmissive
// depth, else 1), as each depth tap blends four comparisons. Along one axis, with the point
// at q texel centres from the first and the taps one texel apart, clamped to [lo, hi]: the
// weights of the kShadowPcfKernel + 1 texels from `first` on, summed over the taps (a tap's
// bilinear weight of a texel is the tent max(0, 1 - |tap - texel|); constant indices only).
void transmissionAxis(float q, float lo, float hi, out float first, out float w[kShadowPcfKernel + 1]) {
  float centre = 0.5 * float(kShadowPcfKernel - 1);
  first = floor(q - centre);  // a tap carried inward by the clamp stays within these texels
  for (int j = 0; j <= kShadowPcfKernel; ++j) {
    w[j] = 0.0;
    for (int k = 0; k < kShadowPcfKernel; ++k) {
      float tap = clamp(q + float(k) - centre, lo, hi);
      w[j] += max(0.0, 1.0 - abs(tap - (first + float(j))));
    }
  }
}

// What a texel takes away from the light: 1 - its rgb where the receiver's biased depth lies
// beyond its nearest transmissive depth, else nothing. The filters sum the losses, so a point
// no transmissive caster covers gets exactly 1 (the opaque mode's image there, bit for bit).
vec3 texelLoss(vec4 texel, float depth) { return depth > texel.a ? vec3(1.0) - texel.rgb : vec3(0.0); }

// Directional: P at `st` in layer `layer`, its biased depth `depth` (the depth taps').
vec3 directionalTransmission(int layer, vec2 st, float depth) {
  int size = textureSize(uDirectionalTransmission, 0).x;
  vec2 q = st * float(size) - 0.5;
  float firstU, firstV, wu[kShadowPcfKernel + 1], wv[kShadowPcfKernel + 1];
  // Unclamped: the depth taps' GL_CLAMP_TO_EDGE is the clamp of the texel index below.
  transmissionAxis(q.x, -1e30, 1e30, firstU, wu);
  transmissionAxis(q.y, -1e30, 1e30, firstV, wv);
  vec3 sum = vec3(0.0);
  for (int b = 0; b <= kShadowPcfKernel; ++b) {
    for (int a = 0; a <= kShadowPcfKernel; ++a) {
      ivec2 at = clamp(ivec2(int(firstU) + a, int(firstV) + b), ivec2(0), ivec2(size - 1));
      sum += wu[a] * wv[b] * texelLoss(texelFetch(uDirectionalTransmission, ivec3(at, layer), 0), depth);
    }
  }
  return vec3(1.0) - sum / float(kShadowPcfKernel * kShadowPcfKernel);
}

// Cube: d = P - the light, on the face with axes e1, e2 at depth m (`major` its component
// along the face's axis), `depth` the taps' biased window depth. The taps stay on the face as
// the depth taps do (clamped to its border texels' centres); each texel is read at its centre.
vec3 cubeTransmission(int layer, vec3 d, vec3 major, vec3 e1, vec3 e2, float m, float depth) {
  int size = textureSize(uCubeTransmission, 0).x;
  float step = 2.0 * m / float(size);
  float last = float(size - 1);
  float firstU, firstV, wu[kShadowPcfKernel + 1], wv[kShadowPcfKernel + 1];
  transmissionAxis((dot(d, e1) + m) / step - 0.5, 0.0, last, firstU, wu);
  transmissionAxis((dot(d, e2) + m) / step - 0.5, 0.0, last, firstV, wv);
  vec3 sum = vec3(0.0);
  for (int b = 0; b <= kShadowPcfKernel; ++b) {
    for (int a = 0; a <= kShadowPcfKernel; ++a) {
      float c1 = (clamp(firstU + float(a), 0.0, last) + 0.5) * step - m;
      float c2 = (clamp(firstV + float(b), 0.0, last) + 0.5) * step - m;
      vec4 texel = texture(uCubeTransmission, vec4(major + c1 * e1 + c2 * e2, float(layer)));
      sum += wu[a] * wv[b] * texelLoss(texel, depth);
    }
  }
  return vec3(1.0) - sum / float(kShadowPcfKernel * kShadowPcfKernel);
}

// The fraction of light i that reaches P: 1 lit, 0 in shadow (section 10.2.2: shadowed iff
// p > stored depth), between them in the penumbra of percentage-closer filtering: the mean of
// a kShadowPcfKernel^2 grid of bilinear comparisons one texel apart (raster/shadow_filter.hpp);
// with transmission maps times what the transmissive casters let through, per channel.
vec3 shadowVisibility(int i, vec3 P) {
  int layer = uLightShadowLayer[i];
  if (layer < 0) return vec3(1.0);
  float centre = 0.5 * float(kShadowPcfKernel - 1);
  float taps = float(kShadowPcfKernel * kShadowPcfKernel);
  if (uLights[i].type == kLightDirectional) {
    if (!kSceneDirectionalShadows) return vec3(1.0);
    vec4 s = uLightMatrix[i] * vec4(P, 1.0);  // q = 1 for the orthographic map
    if (any(lessThan(s.xyz, vec3(0.0))) || any(greaterThan(s.xyz, vec3(1.0)))) return vec3(1.0);
    float texel = 1.0 / float(textureSize(uDirectionalShadows, 0).x);
    // One texel's width nearer the light (the box is as deep as it is wide): a curved
    // receiver's taps where its slope, and so the polygon offset, vanishes.
    float depth = s.z - kShadowTexelBias * texel;
    float lit = 0.0;
    for (int v = 0; v < kShadowPcfKernel; ++v) {
      for (int u = 0; u < kShadowPcfKernel; ++u) {
        vec2 st = s.xy + (vec2(u, v) - centre) * texel;
        lit += texture(uDirectionalShadows, vec4(st, float(layer), depth));
      }
    }
    if (kSceneTransmissionMaps) return lit / taps * directionalTransmission(layer, s.xy, depth);
    return vec3(lit / taps);
  }
  if (!kSceneCubeShadows) return vec3(1.0);
  vec3 d = P - uLights[i].position;
  vec3 a = abs(d);
  float m = max(a.x, max(a.y, a.z));  // view depth in the face GL selects
  float n = uLightNearFar[i].x;
  float f = uLightNearFar[i].y;
  float size = float(textureSize(uCubeShadows, 0).x);
  // One texel's width (2 m / size) nearer the light, as for directional lights.
  float mb = m * (1.0 - kShadowTexelBias * 2.0 / size);
  float z = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * mb);  // (5.52) clip z / w
  if (z > 1.0) return vec3(1.0);  // beyond the map's far plane (only an unbounded shape reaches it)
  // The taps step one texel (2 m / size on the face's plane at depth m) along the face's two
  // axes and stay on P's face (clamped to its border texels' centres): there the receiver's
  // slope is the one the face's polygon offset covers, and every tap has P's depth.
  bool xMajor = a.x == m;
  bool zMajor = !xMajor && a.z == m;
  vec3 e1 = xMajor ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 e2 = zMajor ? vec3(0.0, 1.0, 0.0) : vec3(0.0, 0.0, 1.0);
  float step = 2.0 * m / size;
  float inside = m - 0.5 * step;
  vec3 major = d - dot(d, e1) * e1 - dot(d, e2) * e2;
  float lit = 0.0;
  for (int v = 0; v < kShadowPcfKernel; ++v) {
    for (int u = 0; u < kShadowPcfKernel; ++u) {
      float c1 = clamp(dot(d, e1) + (float(u) - centre) * step, -inside, inside);
      float c2 = clamp(dot(d, e2) + (float(v) - centre) * step, -inside, inside);
      lit += texture(uCubeShadows, vec4(major + c1 * e1 + c2 * e2, float(layer)), 0.5 * z + 0.5);
    }
  }
  if (kSceneTransmissionMaps) {
    return lit / taps * cubeTransmission(layer, d, major, e1, e2, m, 0.5 * z + 0.5);
  }
  return vec3(lit / taps);
}

// Map k at the fragment's uv moved by `texels` level-0 texels; 1 without the map. The
// implicit derivatives of st choose the level (7.20), as the tracer's ray differentials do.
vec4 mapTexel(int k, sampler2D map, vec2 texels) {
  if (!kSceneHasMap[k] || !uHasMap[k]) return vec4(1.0);
  vec2 st = TexCoord_Transform(vTexCoord, uMapOffset[k], uMapRotation[k], uMapScale[k]);
  return texture(map, st + texels / vec2(textureSize(map, 0)));
}

void main() {
  float alpha = 1.0;
  if (kSceneAlphaMask && (uAlphaMask || uBlendPass != 0)) {
    alpha = uAlpha * maskTexelAlpha(uHasMap[kMapDiffuse], uDiffuseMap, vTexCoord,
                                    uMapOffset[kMapDiffuse], uMapRotation[kMapDiffuse],
                                    uMapScale[kMapDiffuse]);
    if (uAlphaMask && !AlphaMask_Admits(alpha, 1.0, uAlphaCutoff)) discard;
    if (uBlendPass == 2 && !AlphaMask_Admits(alpha, 1.0, kBlendSolidAlpha)) discard;
  }
  vec3 P = vWorld;
  vec3 V = uOrthographic ? uCameraBack : normalize(uEye - P);
  vec3 Ni = normalize(vNormal);  // interpolated normals are not unit (section 7.7.3)
  if (dot(Ni, V) < 0.0) Ni = -Ni;  // two-sided, as the ray tracer
  // The maps applied by the shared source (shading/materials.glsl), as in the ray tracer's
  // shadePoint (trace/surface_shading.cpp).
  MaterialTexels texels;
  texels.diffuse = mapTexel(kMapDiffuse, uDiffuseMap, vec2(0.0)).rgb;
  texels.gloss = mapTexel(kMapGloss, uGlossMap, vec2(0.0)).rgb;
  texels.emission = mapTexel(kMapEmission, uEmissionMap, vec2(0.0)).rgb;
  texels.roughness = mapTexel(kMapRoughness, uRoughnessMap, vec2(0.0)).rgb;
  texels.occlusion = mapTexel(kMapOcclusion, uOcclusionMap, vec2(0.0)).r;
  MaterialPoint m = Material_Apply(uMaterial, texels);
  NormalMaps maps;
  maps.hasNormalMap = kSceneHasMap[kMapNormal] && uHasMap[kMapNormal];
  maps.normalTexel = mapTexel(kMapNormal, uNormalMap, vec2(0.0)).rgb;
  maps.normalScale = uNormalScale;
  maps.hasHeightMap = kSceneHasMap[kMapHeight] && uHasMap[kMapHeight];
  maps.heights = vec4(mapTexel(kMapHeight, uHeightMap, vec2(1.0, 0.0)).r,
                      mapTexel(kMapHeight, uHeightMap, vec2(-1.0, 0.0)).r,
                      mapTexel(kMapHeight, uHeightMap, vec2(0.0, 1.0)).r,
                      mapTexel(kMapHeight, uHeightMap, vec2(0.0, -1.0)).r);
  maps.bumpScale = uBumpScale;
  vec3 N = NormalMaps_Apply(maps, vTangent, vTangentSign, Ni);
  // The standard shading equation from the shared source (shading/shading_equation.glsl), as
  // in the ray tracer's WhittedIntegrator::shade; the shadow maps are the raster path's.
  SurfaceFrame frame;
  frame.N = N;
  frame.V = V;
  frame.tangent = vTangent;
  vec3 color = ShadingEquation_Unlit(m, uAmbient);
  for (int i = 0; i < uLightCount; ++i) {
    LightSample s = Light_At(uLights[i], P);
    if (Light_Skipped(N, s)) continue;
    vec3 visible = shadowVisibility(i, P);
    if (all(lessThanEqual(visible, vec3(0.0)))) continue;
    s.color *= visible;  // the filtered shadow scales C_i (7.28)
    color = ShadingEquation_AddLight(color, m, frame, s, uNormalizedLambert);
  }
  // One bounce: a planar mirror shows its reflected image; another mirror the environment
  // only (docs/pipelines.md): the raster path does not see other objects in a curved mirror.
  if (kScenePlanarMirrors && uHasReflection) {
    color += uMirror * texelFetch(uReflection, ivec2(gl_FragCoord.xy), 0).rgb;
  } else if (kSceneReflectsEnvironment && uReflectEnvironment && uMirror != vec3(0.0)) {
    vec3 R = Reflect_Mirror(N, V);  // (6.90)
    color += uMirror * uEnvironmentIntensity * texture(uEnvironment, uWorldToEnvironment * R).rgb;
  }
  oColor = vec4(color, uBlendPass == 1 ? clamp(alpha, 0.0, 1.0) : 1.0);
  oDepth = uOrthographic ? dot(uEye - P, uCameraBack) : length(P - uEye);
  oNormal = vec4(N, 0.0);
  oAlbedo = vec4(m.diffuse, 0.0);
  oId = uObjectId;
}
)";

// The environment behind everything: each pixel's view direction (the inverse of the
// view-projection at the pixel centre) looked up in the cube map; the AOVs get the values
// of a ray that escapes (as the cleared buffers hold).
const char* const kBackgroundFragment = R"(
uniform samplerCube uEnvironment;
uniform mat3 uWorldToEnvironment;
uniform float uEnvironmentIntensity;
uniform mat4 uInverseViewProjection;
uniform vec2 uViewport;
layout(location = 0) out vec4 oColor;
layout(location = 1) out float oDepth;
layout(location = 2) out vec4 oNormal;
layout(location = 3) out vec4 oAlbedo;
layout(location = 4) out float oId;
void main() {
  vec2 ndc = 2.0 * gl_FragCoord.xy / uViewport - vec2(1.0);
  vec4 nearPoint = uInverseViewProjection * vec4(ndc, -1.0, 1.0);
  vec4 farPoint = uInverseViewProjection * vec4(ndc, 1.0, 1.0);
  vec3 D = farPoint.xyz / farPoint.w - nearPoint.xyz / nearPoint.w;
  oColor = vec4(uEnvironmentIntensity * texture(uEnvironment, uWorldToEnvironment * D).rgb, 0.0);
  oDepth = uintBitsToFloat(0x7F800000u);  // +infinity
  oNormal = vec4(0.0);
  oAlbedo = vec4(0.0);
  oId = 0.0;
}
)";

const char* const kShadowVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec2 aTexCoord;
uniform mat4 uModelLightProjection;  // (section 10.2.1) projection * light^-1 * object
out vec2 vTexCoord;
void main() {
  vTexCoord = aTexCoord;
  gl_Position = uModelLightProjection * vec4(aPosition, 1.0);
}
)";

// The casters' alpha test, one for the depth and the transmission passes: whether the
// fragment's point casts no shadow (masked below its cutoff, blended below kBlendSolidAlpha:
// uAlphaCutoff is that for them).
const char* const kCasterAlphaTest = R"(
uniform bool uAlphaMask;
uniform float uAlpha;
uniform float uAlphaCutoff;
uniform bool uHasDiffuseMap;
uniform vec2 uMapOffset;
uniform float uMapRotation;
uniform vec2 uMapScale;
uniform sampler2D uDiffuseMap;
in vec2 vTexCoord;
bool casterMaskedOut() {
  return kSceneAlphaMask && uAlphaMask &&
         !AlphaMask_Admits(uAlpha, maskTexelAlpha(uHasDiffuseMap, uDiffuseMap, vTexCoord, uMapOffset,
                                                  uMapRotation, uMapScale),
                           uAlphaCutoff);
}
)";

// Masked points cast no shadow (the main pass's alpha test; the tracer filters its shadow rays
// alike); nor do blended points of alpha below kBlendSolidAlpha (uAlphaCutoff is that for them).
const char* const kShadowFragment = R"(
void main() {
  if (casterMaskedOut()) discard;
}
)";

// The transmission pass (raster/shadow_maps.hpp): the transmissive casters of one layer with
// their world position and normal, and their clip z and w (both affine in the position, so
// interpolated exactly: their ratio is the fragment's depth in the map's own metric).
const char* const kTransmissionVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 3) in vec2 aTexCoord;
uniform mat4 uModelLightProjection;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
out vec3 vWorld;
out vec3 vNormal;
out vec2 vTexCoord;
out vec2 vClipZW;
void main() {
  vWorld = (uModel * vec4(aPosition, 1.0)).xyz;
  vNormal = uNormalMatrix * aNormal;
  vTexCoord = aTexCoord;
  gl_Position = uModelLightProjection * vec4(aPosition, 1.0);
  vClipZW = gl_Position.zw;
}
)";

// What one transmissive surface lets through toward the receivers, as the tracer's
// passesTransmissive: transmission x (1 - F), F = F_Dielectric(N.V, etaT / etaL) (7.68, 7.61),
// V the light's direction of travel (from the light's side toward the receivers), N the
// interpolated normal turned to V, the indices by the side the outward normal is on (air
// outside): where the light sees the back face the shadow ray enters the object. Alpha is
// the fragment's depth in the depth map's metric (window z: (5.52) for the cube faces) plus
// the depth pass's slope-scaled offset (kShadowOffsetFactor x the depth's slope per texel,
// the GL formula of section 10.2.3 without its units term, a float ulp), so a receiver
// compares with it as with the depth map.
const char* const kTransmissionFragment = R"(
uniform Light uLight;
uniform vec3 uTransmission;
uniform float uIor;
in vec3 vWorld;
in vec3 vNormal;
in vec2 vClipZW;
layout(location = 0) out vec4 oTransmission;
void main() {
  // Derivatives before the discard (they need the whole quad).
  float depth = 0.5 * vClipZW.x / vClipZW.y + 0.5;
  float slope = length(vec2(dFdx(depth), dFdy(depth)));
  if (casterMaskedOut()) discard;
  vec3 V = -Light_At(uLight, vWorld).L;
  bool entering = !gl_FrontFacing;
  float etaL = entering ? 1.0 : uIor;
  float etaT = entering ? uIor : 1.0;
  vec3 N = normalize(vNormal);
  if (dot(N, V) < 0.0) N = -N;
  float F = F_Dielectric(dot(N, V), etaT / etaL);
  oTransmission = vec4(uTransmission * (1.0 - F), depth + kShadowOffsetFactor * slope);
}
)";

// A full-screen triangle for the probe pass.
const char* const kProbeVertex = R"(#version 450 core
void main() {
  vec2 corner = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(corner, 0.0, 1.0);
}
)";

}  // namespace crossray::raster_shaders
