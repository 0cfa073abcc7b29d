// crossray's shared BRDF and light-source terms (book 6.90-6.96, 7.3-7.28, 7.50-7.82).
//
// This file is written ONCE, in the common subset of C++20 and GLSL 4.50 core. The ray tracer
// includes it from shading/brdf.hpp (real = double, real3 = glm::dvec3, CROSSRAY_SHARED =
// inline); the raster path compiles the same bytes, embedded by CMake, after brdf_prelude.glsl
// (real = float, real3 = vec3, CROSSRAY_SHARED empty). Rules that keep both compilers happy:
//   - no references, templates, out/inout parameters, swizzle writes or multi-letter swizzles;
//   - every literal is a real written with a digit after the point (1.0, never 1 or 1.0f);
//   - only functions GLSL has built in and GLM mirrors: max min clamp dot normalize sqrt exp pow
//     cos sin cross length abs;
//   - structs are filled member by member (GLSL constructors and C++ aggregates differ);
//   - every function opens with CROSSRAY_SHARED (inline in C++, which includes the file in
//     many translation units; empty in GLSL), is defined before it is used, never recurses;
//   - overloads differ in parameter types only (GLSL allows no more); ASCII only;
//   - no names that either language reserves (input, output, filter, sample, half, and, or, not).
//
// Vectors: unit length; L from the surface point toward the light, V toward the viewer,
// N the shading normal on the viewer's side, H = normalize(L + V) (7.9). Dot products are
// named NoL = N.L, NoV, NoH, LoH (L.H = V.H by construction).
//
// CONVENTION: a term Fd_* / Fs_* and a per-light function *_PerLight return the radiance
// reflected toward V per unit light colour, rho (N.L) in the notation of (7.50):
//     K = E M + D T A + sum over lights i of  C_i * X_PerLight(...)        (7.28, 7.50)
// so they INCLUDE the cosine N.L and EXCLUDE the light's attenuated colour C_i, which the
// caller multiplies in (with Attenuation_Distance and Attenuation_Spot). D_*, G_* and F_* are
// the bare microfacet factors. Colour arguments come already modulated by their maps:
// diffuse = D T (7.10), specular = S times the gloss map (7.11), gloss = the gloss map
// (7.81); the gloss map is not the geometric factor G (the book writes both G).
//
// Domains (the constructors of materials and lights enforce them, these functions cannot
// throw): slopes m, m_x, m_y > 0; exponents m, p >= 0; indices eta > 0; attenuation
// constants with kc + kl d + kq d^2 > 0 for d >= 0; diffuse fraction 0 <= k <= 1.

const real kBrdfPi = 3.14159265358979323846;

// Reflection and refraction (6.4) ---------------------------------------------------------

// Mirror direction (6.90): R = 2 (N.L) N - L. For a traced ray with direction D, L = -D.
CROSSRAY_SHARED real3 Reflect_Mirror(real3 N, real3 L) {
  return 2.0 * dot(N, L) * N - L;
}

struct Refraction {
  real3 direction;               // T of (6.96), or the mirror direction (6.90) under TIR
  bool totalInternalReflection;  // the radicand of (6.96) was negative
};

// Snell refraction (6.91-6.96): etaL sin(thetaL) = etaT sin(thetaT), etaL the index of the
// medium the light leaves, etaT the one it enters (6.91). Needs N.L >= 0: for a ray leaving an
// object flip N and swap the indices first. A negative radicand, possible only when
// etaL > etaT, is total internal reflection, where the book reflects instead (6.90).
CROSSRAY_SHARED Refraction Refract_Snell(real3 N, real3 L, real etaL, real etaT) {
  real ratio = etaL / etaT;
  real NoL = dot(N, L);
  real radicand = 1.0 - ratio * ratio * (1.0 - NoL * NoL);
  Refraction result;
  result.totalInternalReflection = radicand < 0.0;
  if (result.totalInternalReflection) {
    result.direction = Reflect_Mirror(N, L);
  } else {
    result.direction = (ratio * NoL - sqrt(radicand)) * N - ratio * L;
  }
  return result;
}

// Fresnel (7.56-7.70) ----------------------------------------------------------------------

// Unpolarized reflectance of a dielectric, the book's exact form (7.68) with
// g = sqrt(eta^2 - 1 + (L.H)^2) (7.64); eta = eta2/eta1 is the relative index (7.61) and
// L.H = cos(theta1). Equals the mean of the tan/sin forms (7.56)-(7.58); 1 at grazing and
// ((eta - 1)/(eta + 1))^2 at normal incidence (7.69). An imaginary g (eta < 1 beyond the
// critical angle) is total internal reflection: F = 1; g = 0 is the same limit.
CROSSRAY_SHARED real F_Dielectric(real LoH, real eta) {
  real c = clamp(LoH, 0.0, 1.0);
  real g2 = eta * eta - 1.0 + c * c;
  if (g2 <= 0.0) return 1.0;
  real g = sqrt(g2);
  real a = (g - c) / (g + c);
  real b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
  return 0.5 * a * a * (b * b + 1.0);
}

// (7.68) per colour channel, one relative index per R, G, B (7.70).
CROSSRAY_SHARED real3 F_Dielectric(real LoH, real3 eta) {
  return real3(F_Dielectric(LoH, eta.x), F_Dielectric(LoH, eta.y), F_Dielectric(LoH, eta.z));
}

// S = 1 would make (7.70) divide by zero; the clamp caps eta near 4e4, F(0) = 0.9999.
const real kMaxNormalReflectance = 0.9999;

// Relative index from the normal-incidence reflectance S, the specular colour, per channel
// (7.70): eta = (1 + sqrt(S)) / (1 - sqrt(S)), the inverse of (7.69).
CROSSRAY_SHARED real eta_FromSpecular(real S) {
  real s = sqrt(clamp(S, 0.0, kMaxNormalReflectance));
  return (1.0 + s) / (1.0 - s);
}

CROSSRAY_SHARED real3 eta_FromSpecular(real3 S) {
  return real3(eta_FromSpecular(S.x), eta_FromSpecular(S.y), eta_FromSpecular(S.z));
}

// Microfacet distribution (7.71-7.74) ------------------------------------------------------

// Isotropic Beckmann distribution with the BOOK's constant (7.71), m the RMS slope:
// D = exp(((N.H)^2 - 1) / (m^2 (N.H)^2)) / (4 m^2 (N.H)^4). The book puts pi in the BRDF's
// denominator (7.54), so this is pi/4 times the normalized Beckmann of pbrt; the complete
// rho_s agrees with theirs, D alone does not. Facets facing away have D = 0.
// Near N.H = 0 the exponential underflows to 0 long before (N.H)^4 does, except when both do
// and 0/0 would follow: hence the test of the exponential.
CROSSRAY_SHARED real D_Beckmann(real NoH, real m) {
  if (NoH <= 0.0) return 0.0;
  real m2 = m * m;
  real NoH2 = NoH * NoH;
  real e = exp((NoH2 - 1.0) / (m2 * NoH2));
  return e > 0.0 ? e / (4.0 * m2 * NoH2 * NoH2) : 0.0;
}

// (T.P)^2 of (7.72), P = the unit projection of H onto the tangent plane (7.73), T the unit
// tangent along which the slope is m_x. In tangent space this is H_x^2 / (H_x^2 + H_y^2)
// (7.88-7.89). When H is parallel to N, P is undefined, but (7.72) multiplies its factor by
// (N.H)^2 - 1 = 0, so any value is right: 0.
CROSSRAY_SHARED real ToP2_FromHalfVector(real3 N, real3 T, real3 H) {
  real3 P = H - dot(N, H) * N;
  real P2 = dot(P, P);
  if (P2 <= 0.0) return 0.0;
  real ToP = dot(T, P);
  return min(ToP * ToP / P2, 1.0);
}

// Anisotropic Beckmann distribution (7.72), book constant 1 / (4 m_x m_y (N.H)^4) (not pbrt's):
// slope m_x along T, m_y along the bitangent; ToP2 from ToP2_FromHalfVector. m_x = m_y gives
// (7.71). A mixture (7.74) is a weighted sum of these values.
CROSSRAY_SHARED real D_BeckmannAnisotropic(real NoH, real ToP2, real mx, real my) {
  if (NoH <= 0.0) return 0.0;
  real NoH2 = NoH * NoH;
  real slope2 = ToP2 / (mx * mx) + (1.0 - ToP2) / (my * my);
  real e = exp(slope2 * (NoH2 - 1.0) / NoH2);
  return e > 0.0 ? e / (4.0 * mx * my * NoH2 * NoH2) : 0.0;  // as in D_Beckmann
}

// Geometric attenuation (7.75-7.80) --------------------------------------------------------

// V-groove masking and shadowing: G = min(1, 2 (N.H)(N.V) / (L.H), 2 (N.H)(N.L) / (L.H))
// (7.80), with V.H = L.H; saturated to [0, 1] as in the tangent-space form (7.87).
CROSSRAY_SHARED real G_CookTorrance(real NoL, real NoV, real NoH, real LoH) {
  if (LoH <= 0.0) return 0.0;
  real masking = 2.0 * NoH * NoV / LoH;    // after reflection, toward V
  real shadowing = 2.0 * NoH * NoL / LoH;  // before reflection, from L
  return clamp(min(masking, shadowing), 0.0, 1.0);
}

// Diffuse and specular terms ---------------------------------------------------------------

// Half vector (7.9). L = -V leaves it undefined: the zero vector, so every N.H term vanishes.
CROSSRAY_SHARED real3 HalfVector(real3 L, real3 V) {
  real3 sum = L + V;
  real sum2 = dot(sum, sum);
  return sum2 > 0.0 ? sum / sqrt(sum2) : real3(0.0);
}

// Lambert per unit diffuse colour: the book's max(N.L, 0) (7.6, 7.28), or, chosen explicitly
// with normalized = true, the energy-conserving rho = D/pi, giving max(N.L, 0)/pi.
CROSSRAY_SHARED real Fd_Lambert(real NoL, bool normalized) {
  real cosine = max(NoL, 0.0);
  return normalized ? cosine / kBrdfPi : cosine;
}

// Blinn's specular term max(N.H, 0)^m (N.L > 0) (7.8, 7.28 with its clamps restored). The
// boolean removes highlights where N.H > 0 but the light is behind the surface (Ex 7.3). It is
// the product rho (N.L) of (7.50)-(7.51): the BRDF alone divides by N.L and blows up at
// grazing light. The early return also keeps pow off 0, undefined in GLSL for m = 0.
CROSSRAY_SHARED real Fs_BlinnPhong(real NoL, real NoH, real m) {
  if (NoL <= 0.0 || NoH <= 0.0) return 0.0;
  return pow(NoH, m);
}

// Cook-Torrance specular term rho_s (N.L) = F D G / (pi (N.V)) (7.54, 7.82) for a
// distribution value Dm (D_Beckmann or D_BeckmannAnisotropic, book constant) and Fresnel
// values F (F_Dielectric per channel). Zero unless N.L > 0 and N.V > 0 (7.82).
CROSSRAY_SHARED real3 Fs_CookTorrance(real NoL, real NoV, real NoH, real LoH, real Dm, real3 F) {
  if (NoL <= 0.0 || NoV <= 0.0) return real3(0.0);
  return F * (Dm * G_CookTorrance(NoL, NoV, NoH, LoH) / (kBrdfPi * NoV));
}

// Per-light functions (the CONVENTION above) -----------------------------------------------

// One light's bracket of the standard shading equation (7.28), without C_i:
// diffuse (N.L) + specular (N.H)^m (N.L > 0), both dot products clamped (7.28 omits the max).
CROSSRAY_SHARED real3 BlinnPhong_PerLight(real3 N, real3 L, real3 V, real3 diffuse,
                                          real3 specular, real m, bool normalizedLambert) {
  real NoL = dot(N, L);
  real3 reflected = diffuse * Fd_Lambert(NoL, normalizedLambert);
  // No specular colour, no lobe: skipping pow changes no value (S (N.H)^m = 0 for S = 0).
  if (specular.x + specular.y + specular.z > 0.0) {
    reflected = reflected + specular * Fs_BlinnPhong(NoL, dot(N, HalfVector(L, V)), m);
  }
  return reflected;
}

// The energy split of (7.53) as (7.81) applies it: k diffuse Fd + (1 - k) gloss Fs.
CROSSRAY_SHARED real3 CookTorrance_Split(real k, real3 diffuse, real Fd, real3 gloss, real3 Fs) {
  return k * diffuse * Fd + (1.0 - k) * gloss * Fs;
}

// One light's Cook-Torrance radiance without C_i (7.81-7.82):
// k diffuse (N.L) + (1 - k) gloss F D_m G / (pi (N.V)), Beckmann slope m, eta per channel
// (7.70), the Lambert variant as in Fd_Lambert. The light is skipped, diffuse included, when
// N.L <= 0 or N.V <= 0.
CROSSRAY_SHARED real3 CookTorrance_PerLight(real3 N, real3 L, real3 V, real3 diffuse,
                                            real3 gloss, real3 eta, real m, real k,
                                            bool normalizedLambert) {
  real NoL = dot(N, L);
  real NoV = dot(N, V);
  if (NoL <= 0.0 || NoV <= 0.0) return real3(0.0);
  real3 H = normalize(L + V);  // |L + V| >= N.L + N.V > 0 here
  real NoH = dot(N, H);
  real LoH = dot(L, H);
  real3 Fs = Fs_CookTorrance(NoL, NoV, NoH, LoH, D_Beckmann(NoH, m), F_Dielectric(LoH, eta));
  return CookTorrance_Split(k, diffuse, Fd_Lambert(NoL, normalizedLambert), gloss, Fs);
}

// The same with the anisotropic distribution (7.72): T the unit tangent of slope mx, my along
// the bitangent.
CROSSRAY_SHARED real3 CookTorranceAnisotropic_PerLight(real3 N, real3 T, real3 L, real3 V,
                                                       real3 diffuse, real3 gloss, real3 eta,
                                                       real mx, real my, real k,
                                                       bool normalizedLambert) {
  real NoL = dot(N, L);
  real NoV = dot(N, V);
  if (NoL <= 0.0 || NoV <= 0.0) return real3(0.0);
  real3 H = normalize(L + V);
  real NoH = dot(N, H);
  real LoH = dot(L, H);
  real Dm = D_BeckmannAnisotropic(NoH, ToP2_FromHalfVector(N, T, H), mx, my);
  real3 Fs = Fs_CookTorrance(NoL, NoV, NoH, LoH, Dm, F_Dielectric(LoH, eta));
  return CookTorrance_Split(k, diffuse, Fd_Lambert(NoL, normalizedLambert), gloss, Fs);
}

// Light sources (7.3-7.5) ------------------------------------------------------------------

// Distance attenuation of point and spot lights (7.3): C = C0 / (kc + kl d + kq d^2),
// d = |P - Q|. Directional lights are not attenuated.
CROSSRAY_SHARED real Attenuation_Distance(real d, real kc, real kl, real kq) {
  return 1.0 / (kc + kl * d + kq * d * d);
}

// Spot falloff (7.4-7.5): max(-R.L, 0)^p, R the unit spot axis (the direction of emission),
// L the unit vector from the surface point toward the light. No cone cutoff: the book has
// none and the GL path sets GL_SPOT_CUTOFF = 90. Zero at and beyond 90 degrees from
// the axis for every p >= 0 (pow(0, 0) is undefined in GLSL).
CROSSRAY_SHARED real Attenuation_Spot(real3 R, real3 L, real p) {
  real cosine = -dot(R, L);
  return cosine > 0.0 ? pow(cosine, p) : 0.0;
}

// Where a light reaches a surface point P (section 7.2). type: 0 directional, 1 point, 2 spot
// (LightType's order). position: point and spot; direction: unit, the direction a
// directional light travels or a spot's axis R; attenuation: (kc, kl, kq).
// L is unit, from P toward the light; distance < 0 means infinitely far (directional);
// factor is the attenuation (7.3) times the spot falloff (7.4), 1 for directional lights.
struct LightSample {
  real3 L;
  real distance;
  real factor;
};

CROSSRAY_SHARED LightSample Light_At(int type, real3 position, real3 direction,
                                     real3 attenuation, real spotExponent, real3 P) {
  LightSample s;
  if (type == 0) {
    s.L = -direction;
    s.distance = -1.0;
    s.factor = 1.0;
    return s;
  }
  real3 toLight = position - P;
  s.distance = length(toLight);
  s.L = toLight / s.distance;
  s.factor = Attenuation_Distance(s.distance, attenuation.x, attenuation.y, attenuation.z);
  if (type == 2) s.factor = s.factor * Attenuation_Spot(direction, s.L, spotExponent);
  return s;
}

// Materials ---------------------------------------------------------------------------------

// The x axis of the tangent frame (7.37): the tangent made orthogonal to the unit normal N by
// Gram-Schmidt (7.38) and normalized; a fixed axis made orthogonal to N when the tangent is
// (nearly) parallel to it. `threshold` is the relative length below which that happens
// (the precision of the caller's arithmetic).
CROSSRAY_SHARED real3 TangentFrameX(real3 tangent, real3 N, real threshold) {
  real3 t = tangent - dot(N, tangent) * N;
  real len = length(t);
  if (len > threshold * length(tangent)) return t / len;
  real3 axis = abs(N.x) < 0.9 ? real3(1.0, 0.0, 0.0) : real3(0.0, 1.0, 0.0);
  return normalize(cross(N, cross(axis, N)));
}

// The per-light term of a material (the CONVENTION at the top of this file): model 0
// Blinn-Phong (7.28), 1 Cook-Torrance with the isotropic Beckmann distribution (7.71, 7.81),
// 2 Cook-Torrance with the anisotropic one (7.72), m_x along the unit tangent T. For
// Cook-Torrance, specular is the normal-incidence reflectance giving eta per channel (7.70);
// gloss is the Cook-Torrance gloss map G (7.81); Blinn-Phong's is already in specular (7.11).
CROSSRAY_SHARED real3 Material_PerLight(int model, real3 N, real3 T, real3 L, real3 V,
                                        real3 diffuse, real3 specular, real3 gloss,
                                        real shininess, real mx, real my, real k,
                                        bool normalizedLambert) {
  if (model == 0) {
    return BlinnPhong_PerLight(N, L, V, diffuse, specular, shininess, normalizedLambert);
  }
  real3 eta = eta_FromSpecular(specular);
  if (model == 1) {
    return CookTorrance_PerLight(N, L, V, diffuse, gloss, eta, mx, k, normalizedLambert);
  }
  return CookTorranceAnisotropic_PerLight(N, T, L, V, diffuse, gloss, eta, mx, my, k,
                                          normalizedLambert);
}

// Texture maps (7.10, 7.11, 7.22, 7.29-7.40) ----------------------------------------------------
// Both pipelines sample their maps their own way (the tracer's MipChain, GL's samplers, one
// filter: texture/texture.hpp) and hand the texels to these functions, so what a map does to
// the shading is written once.

// KHR_texture_transform's order (docs/textures.md): st = T(offset) R(rotation) S(scale) uv,
// R rotating by `rotation` radians as the extension's reference matrix does
// (s' = cos s + sin t, t' = -sin s + cos t).
CROSSRAY_SHARED real2 TexCoord_Transform(real2 uv, real2 offset, real rotation, real2 scale) {
  real2 p = real2(uv.x * scale.x, uv.y * scale.y);
  real c = cos(rotation);
  real s = sin(rotation);
  return real2(c * p.x + s * p.y + offset.x, -s * p.x + c * p.y + offset.y);
}

// The same linear map without the offset, for derivatives: d(st) = R S d(uv).
CROSSRAY_SHARED real2 TexCoord_TransformDerivative(real2 duv, real rotation, real2 scale) {
  return TexCoord_Transform(duv, real2(0.0, 0.0), rotation, scale);
}

// A tangent-space normal from a normal map's texel (7.16 inverted: n = 2 c - 1), x and y
// scaled by `scale` (glTF's normalTexture.scale), normalized, in the frame (T, B, N) with
// B = sign (N x T) the direction of increasing t (7.40). Normal maps follow glTF's (and
// OpenGL-style tools') convention that green points UP the image; t runs DOWN the image
// (t = 0 is the top row, docs/textures.md), so green is -B and its component is negated.
// With a glTF file's tangents (sign = -w, docs/gltf.md) this is glTF's T x + w (N x T) y + N z.
CROSSRAY_SHARED real3 NormalMap_Decode(real3 texel, real scale) {
  real3 n = 2.0 * texel - real3(1.0);
  return normalize(real3(scale * n.x, -scale * n.y, n.z));
}

// A tangent-space normal from a height map (7.29, 7.30): S = <1, 0, a (H(s+) - H(s-))>,
// T = <0, 1, a (H(t+) - H(t-))>, N = <-S_z, -T_z, 1> / sqrt(S_z^2 + T_z^2 + 1), where H(s+-)
// and H(t+-) are the heights one level-0 texel to either side. A flat map gives <0, 0, 1>.
CROSSRAY_SHARED real3 BumpMap_Normal(real hsPlus, real hsMinus, real htPlus, real htMinus, real a) {
  real Sz = a * (hsPlus - hsMinus);
  real Tz = a * (htPlus - htMinus);
  return real3(-Sz, -Tz, 1.0) / sqrt(Sz * Sz + Tz * Tz + 1.0);
}

// Tangent space to world (7.37): n.x T + n.y B + n.z N with the orthonormal frame
// T' = TangentFrameX(tangent, N) (Gram-Schmidt, 7.38) and B' = sign (N x T') (7.40, Listing 7.1).
// `threshold` as in TangentFrameX.
CROSSRAY_SHARED real3 TangentSpace_ToWorld(real3 n, real3 tangent, real sign, real3 N, real threshold) {
  real3 T = TangentFrameX(tangent, N, threshold);
  real3 B = sign * cross(N, T);
  return normalize(n.x * T + n.y * B + n.z * N);
}

// A material at one point with its maps applied: what Material_PerLight, the ambient term
// and the emission take.
struct MaterialPoint {
  int model;         // Material_PerLight's: 0 Blinn-Phong, 1 Cook-Torrance, 2 anisotropic
  real3 emission;    // E M (7.22)
  real3 diffuse;     // D T (7.10)
  real3 specular;    // Blinn-Phong: S G (7.11); Cook-Torrance: the reflectance giving eta (7.70)
  real3 gloss;       // Cook-Torrance: G (7.81); Blinn-Phong: 1, G being in specular
  real shininess;
  real mx;
  real my;
  real k;
  real occlusion;    // multiplies the ambient term; 1 without an occlusion map
};

// A roughness texel of 0 would make the Beckmann D divide by 0: glTF's roughness gives a
// slope of at least kMinMappedSlope, a Cook-Torrance roughness map a factor of at least
// kMinRoughnessFactor.
const real kMinMappedSlope = 0.01;
const real kMinRoughnessFactor = 0.01;
// glTF's dielectric normal-incidence reflectance (F0 = 0.04, index 1.5).
const real kDielectricReflectance = 0.04;

// Applies the maps to a material (model 0, 1, 2 as Material_PerLight; 3 = glTF
// metallic-roughness, converted to isotropic Cook-Torrance here). Texels of absent maps are 1.
//   diffuseTexel  T (7.10); glTF base colour          glossTexel  G (7.11, 7.81)
//   emissionTexel M (7.22)                           occlusion   glTF occlusion (R)
//   roughnessTexel: Cook-Torrance: .x multiplies m_x and m_y; glTF: .y roughness, .z metallic.
// Metallic-roughness mapping (docs/gltf.md): D = base colour, S = mix(0.04, base colour,
// metallic), m = max(roughness^2, 0.01), k = (1 - metallic) / 2.
CROSSRAY_SHARED MaterialPoint Material_Apply(int model, real3 emission, real3 diffuse,
                                             real3 specular, real shininess, real mx, real my,
                                             real k, real metallic, real roughness,
                                             real3 diffuseTexel, real3 glossTexel,
                                             real3 emissionTexel, real3 roughnessTexel,
                                             real occlusion) {
  MaterialPoint p;
  p.model = model;
  p.emission = emission * emissionTexel;
  p.diffuse = diffuse * diffuseTexel;
  p.specular = specular;
  p.gloss = glossTexel;
  p.shininess = shininess;
  p.mx = mx;
  p.my = my;
  p.k = k;
  p.occlusion = occlusion;
  if (model == 0) {
    p.specular = specular * glossTexel;
    p.gloss = real3(1.0);
  } else if (model == 3) {
    real metal = clamp(metallic * roughnessTexel.z, 0.0, 1.0);
    real rough = clamp(roughness * roughnessTexel.y, 0.0, 1.0);
    p.model = 1;
    p.specular = (1.0 - metal) * real3(kDielectricReflectance) + metal * p.diffuse;
    p.mx = max(rough * rough, kMinMappedSlope);
    p.my = p.mx;
    p.k = 0.5 * (1.0 - metal);
  } else {
    real factor = max(roughnessTexel.x, kMinRoughnessFactor);
    p.mx = mx * factor;
    p.my = my * factor;
  }
  return p;
}

// glTF's alpha mask (alphaMode MASK): a point is there when its alpha, the material's factor
// times the base-colour map's texel alpha (1 without a map), reaches the cutoff.
CROSSRAY_SHARED bool AlphaMask_Admits(real alpha, real texelAlpha, real cutoff) {
  return alpha * texelAlpha >= cutoff;
}
