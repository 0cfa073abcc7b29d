#include "raster/raster_shaders.hpp"

namespace crossray::raster_shaders {

const char* const kMainVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aTangent;
uniform mat4 uModel;
uniform mat4 uModelViewProjection;  // product formed in double on the CPU
uniform mat3 uNormalMatrix;         // inverse transpose of the model matrix (F16)
out vec3 vWorld;
out vec3 vNormal;
out vec3 vTangent;
void main() {
  vWorld = (uModel * vec4(aPosition, 1.0)).xyz;
  vNormal = uNormalMatrix * aNormal;
  vTangent = mat3(uModel) * aTangent;  // tangents transform as directions
  gl_Position = uModelViewProjection * vec4(aPosition, 1.0);
}
)";

const char* const kMainFragment = R"(
const int kMaxLights = 16;
uniform int uLightCount;
uniform int uLightType[kMaxLights];  // 0 directional, 1 point, 2 spot
uniform vec3 uLightPosition[kMaxLights];
uniform vec3 uLightDirection[kMaxLights];  // unit; the direction the light travels / spot axis
uniform vec3 uLightColor[kMaxLights];
uniform vec3 uLightAttenuation[kMaxLights];  // kc, kl, kq (7.3)
uniform float uLightSpotExponent[kMaxLights];
uniform int uLightShadowLayer[kMaxLights];  // -1: no shadow map
uniform mat4 uLightMatrix[kMaxLights];      // directional: world -> <s, t, p> (F85)
uniform vec2 uLightNearFar[kMaxLights];     // point/spot: the cube faces' frustum
uniform sampler2DArrayShadow uDirectionalShadows;
uniform samplerCubeArrayShadow uCubeShadows;

uniform vec3 uEye;
uniform bool uOrthographic;
uniform vec3 uCameraBack;
uniform vec3 uAmbient;
uniform bool uNormalizedLambert;

uniform int uBrdf;  // 0 Blinn-Phong, 1 Cook-Torrance, 2 anisotropic Cook-Torrance
uniform vec3 uEmission;
uniform vec3 uDiffuse;
uniform vec3 uSpecular;
uniform float uShininess;
uniform float uRoughnessX;
uniform float uRoughnessY;
uniform float uDiffuseFraction;
uniform float uObjectId;

in vec3 vWorld;
in vec3 vNormal;
in vec3 vTangent;
layout(location = 0) out vec4 oColor;
layout(location = 1) out float oDepth;
layout(location = 2) out vec4 oNormal;
layout(location = 3) out vec4 oAlbedo;
layout(location = 4) out float oId;

// 1 where the light reaches P, 0 in shadow (F85: shadowed iff p > stored depth).
float shadowVisibility(int i, vec3 P) {
  int layer = uLightShadowLayer[i];
  if (layer < 0) return 1.0;
  if (uLightType[i] == 0) {
    vec4 s = uLightMatrix[i] * vec4(P, 1.0);  // q = 1 for the orthographic map
    if (any(lessThan(s.xyz, vec3(0.0))) || any(greaterThan(s.xyz, vec3(1.0)))) return 1.0;
    return texture(uDirectionalShadows, vec4(s.xy, float(layer), s.z));
  }
  vec3 d = P - uLightPosition[i];
  float m = max(abs(d.x), max(abs(d.y), abs(d.z)));  // view depth in the face GL selects
  float n = uLightNearFar[i].x;
  float f = uLightNearFar[i].y;
  float z = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * m);  // (5.52) clip z / w
  return texture(uCubeShadows, vec4(d, float(layer)), 0.5 * z + 0.5);  // (F85) viewport
}

void main() {
  vec3 P = vWorld;
  vec3 V = uOrthographic ? uCameraBack : normalize(uEye - P);
  vec3 N = normalize(vNormal);  // interpolated normals are not unit (P14)
  if (dot(N, V) < 0.0) N = -N;  // two-sided, as the ray tracer (C8)
  vec3 color = uEmission + uDiffuse * uAmbient;  // (7.28)
  for (int i = 0; i < uLightCount; ++i) {
    // Light_At and Material_PerLight come from the shared source (shading/brdf.glsl), as in
    // the ray tracer's WhittedIntegrator::directLight.
    LightSample s = Light_At(uLightType[i], uLightPosition[i], uLightDirection[i],
                             uLightAttenuation[i], uLightSpotExponent[i], P);
    vec3 L = s.L;
    vec3 C = s.factor * uLightColor[i];
    if (dot(N, L) <= 0.0 || C == vec3(0.0)) continue;  // (N.L > 0) of (7.28)
    if (shadowVisibility(i, P) <= 0.0) continue;
    // float: a tangent shorter than 1e-5 of its length after Gram-Schmidt is parallel to N.
    vec3 T = uBrdf == 2 ? TangentFrameX(vTangent, N, 1e-5) : vTangent;
    vec3 reflected = Material_PerLight(uBrdf, N, T, L, V, uDiffuse, uSpecular, uShininess,
                                       uRoughnessX, uRoughnessY, uDiffuseFraction,
                                       uNormalizedLambert);
    color += C * reflected;
  }
  oColor = vec4(color, 1.0);
  oDepth = uOrthographic ? dot(uEye - P, uCameraBack) : length(P - uEye);
  oNormal = vec4(N, 0.0);
  oAlbedo = vec4(uDiffuse, 0.0);
  oId = uObjectId;
}
)";

const char* const kShadowVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uModelLightProjection;  // (F84) projection * light^-1 * object
void main() { gl_Position = uModelLightProjection * vec4(aPosition, 1.0); }
)";

const char* const kShadowFragment = R"(#version 450 core
void main() {}
)";

// A full-screen triangle for the probe pass.
const char* const kProbeVertex = R"(#version 450 core
void main() {
  vec2 corner = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(corner, 0.0, 1.0);
}
)";

}  // namespace crossray::raster_shaders
