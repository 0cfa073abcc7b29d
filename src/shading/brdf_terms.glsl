// crossray's shared shading source, part 1 of 4: the BRDF terms (the book's 6.90-6.96,
// 7.3-7.28 and 7.50-7.82).
//
// The shared source is written ONCE, in the common subset of C++20 and GLSL 4.50 core, in four
// files included in this order: brdf_terms.glsl (the terms), lights.glsl (what reaches a
// point from a light), materials.glsl (materials and their maps), shading_equation.glsl (the
// standard shading equation's sum). The ray tracer includes them from shading/brdf.hpp
// (real = double, real3 = glm::dvec3, CROSSRAY_SHARED = inline); the raster path compiles the
// same bytes, embedded by CMake, after brdf_prelude.glsl (real = float, real3 = vec3,
// CROSSRAY_SHARED empty). Rules that keep both compilers happy:
//   - no references, templates, out/inout parameters, swizzle writes or multi-letter swizzles;
//   - every literal is a real written with a digit after the point (1.0, never 1 or 1.0f),
//     except int constants;
//   - only functions GLSL has built in and GLM mirrors: max min clamp dot normalize sqrt exp pow
//     cos sin cross length abs;
//   - structs are filled member by member (GLSL constructors and C++ aggregates differ);
//   - every function opens with CROSSRAY_SHARED (inline in C++, which includes the file in
//     many translation units; empty in GLSL), is defined before it is used, never recurses;
//   - overloads differ in parameter types only (GLSL allows no more); ASCII only;
//   - no names that either language reserves (input, output, filter, sample, half, and, or, not);
//   - the precision-dependent constant kParallelThreshold comes from the including side
//     (brdf.hpp, brdf_prelude.glsl).
//
// Vectors: unit length; L from the surface point toward the light, V toward the viewer,
// N the shading normal on the viewer's side, H = normalize(L + V) (7.9). Dot products are
// named NoL = N.L, NoV, NoH, LoH (L.H = V.H by construction).
//
// CONVENTION: a term Fd_* / Fs_* and a per-light function *_PerLight return the radiance
// reflected toward V per unit light colour, rho (N.L) in the notation of (7.50):
//     K = E M + D T A + sum over lights i of  C_i * X_PerLight(...)        (7.28, 7.50)
// so they INCLUDE the cosine N.L and EXCLUDE the light's attenuated colour C_i (Light_At,
// lights.glsl), which ShadingEquation_AddLight (shading_equation.glsl) multiplies in.
// D_*, G_* and F_* are the bare microfacet factors. Colour arguments come already modulated by
// their maps: diffuse = D T (7.10), specular = S times the gloss map (7.11), gloss = the gloss
// map (7.81); the gloss map is not the geometric factor G (the book writes both G).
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

// Phong's specular term max(R.L, 0)^m (N.L > 0) (7.7), R = 2 (N.V) N - V the reflection of V
// about N (the mirror direction 6.90 with V for L); R.L equals V.R_L, R_L the reflection of L.
// Clamped and written as the product rho (N.L) as Fs_BlinnPhong is; the early return keeps
// pow off 0 as there.
CROSSRAY_SHARED real Fs_Phong(real NoL, real RoL, real m) {
  if (NoL <= 0.0 || RoL <= 0.0) return 0.0;
  return pow(RoL, m);
}

// Cook-Torrance specular term rho_s (N.L) = F D G / (pi (N.V)) (7.54, 7.82) for a
// distribution value Dm (D_Beckmann or D_BeckmannAnisotropic, book constant) and Fresnel
// values F (F_Dielectric per channel). Zero unless N.L > 0 and N.V > 0 (7.82).
CROSSRAY_SHARED real3 Fs_CookTorrance(real NoL, real NoV, real NoH, real LoH, real Dm, real3 F) {
  if (NoL <= 0.0 || NoV <= 0.0) return real3(0.0);
  return F * (Dm * G_CookTorrance(NoL, NoV, NoH, LoH) / (kBrdfPi * NoV));
}

// glTF 2.0's metallic-roughness BRDF (the glTF specification, Appendix B) -----------------
// Beyond the book: the model glTF files are authored for, as the Khronos glTF Sample Viewer
// evaluates it (docs/gltf.md, "The glTF BRDF"). alpha = roughness^2.

// glTF's dielectric normal-incidence reflectance: F0 = ((1.5 - 1) / (1.5 + 1))^2 = 0.04 for the
// index 1.5 (7.69).
const real kDielectricReflectance = 0.04;

// Trowbridge-Reitz (GGX) distribution, normalized (Appendix B.3.3):
// D = alpha^2 chi+(N.H) / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2).
CROSSRAY_SHARED real D_GGX(real NoH, real alpha) {
  if (NoH <= 0.0) return 0.0;
  real a2 = alpha * alpha;
  real f = NoH * NoH * (a2 - 1.0) + 1.0;
  return a2 / (kBrdfPi * f * f);
}

// Smith's joint height-correlated visibility V = G / (4 |N.L| |N.V|) of the Sample Viewer:
// V = 0.5 / (N.L sqrt((N.V)^2 (1 - alpha^2) + alpha^2) + N.V sqrt((N.L)^2 (1 - alpha^2) +
// alpha^2)); 0 when the denominator vanishes (N.L = N.V = 0).
CROSSRAY_SHARED real V_GGX(real NoL, real NoV, real alpha) {
  real a2 = alpha * alpha;
  real ggxV = NoL * sqrt(NoV * NoV * (1.0 - a2) + a2);
  real ggxL = NoV * sqrt(NoL * NoL * (1.0 - a2) + a2);
  real ggx = ggxV + ggxL;
  return ggx > 0.0 ? 0.5 / ggx : 0.0;
}

// Schlick's Fresnel weight (1 - |V.H|)^5 (Appendix B.3.4): F = F0 + (1 - F0) weight.
CROSSRAY_SHARED real Schlick_Weight(real VoH) {
  real w = 1.0 - min(abs(VoH), 1.0);
  real w2 = w * w;
  return w2 * w2 * w;
}

// One light's radiance without C_i (the CONVENTION above) under the glTF BRDF, f (N.L) with
//   f = mix(dielectric, metal, metallic),
//   dielectric = fresnel_mix(ior 1.5: F = 0.04 + 0.96 weight, base = baseColor / pi,
//                            layer = D V) = (1 - F) baseColor / pi + F D V,
//   metal = conductor_fresnel(f0 = baseColor: baseColor + (1 - baseColor) weight) D V,
// the dot products clamped to [0, 1] as the Sample Viewer clamps them. The diffuse term is
// always Lambert over pi (the spec's), whatever the scene's `lambert`.
CROSSRAY_SHARED real3 GltfMetallicRoughness_PerLight(real3 N, real3 L, real3 V, real3 baseColor,
                                                     real metallic, real alpha) {
  real NoL = clamp(dot(N, L), 0.0, 1.0);
  if (NoL <= 0.0) return real3(0.0);
  real NoV = clamp(dot(N, V), 0.0, 1.0);
  real3 H = HalfVector(L, V);
  real NoH = clamp(dot(N, H), 0.0, 1.0);
  real VoH = clamp(dot(V, H), 0.0, 1.0);
  real layer = D_GGX(NoH, alpha) * V_GGX(NoL, NoV, alpha);
  real weight = Schlick_Weight(VoH);
  real dielectricF = kDielectricReflectance + (1.0 - kDielectricReflectance) * weight;
  real3 dielectric = (1.0 - dielectricF) * baseColor / kBrdfPi + real3(dielectricF * layer);
  real3 metal = (baseColor + (real3(1.0) - baseColor) * weight) * layer;
  return ((1.0 - metallic) * dielectric + metallic * metal) * NoL;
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

// The same bracket with Phong's lobe (7.7) in place of Blinn's: diffuse (N.L) +
// specular (R.L)^m (N.L > 0), both dot products clamped.
CROSSRAY_SHARED real3 Phong_PerLight(real3 N, real3 L, real3 V, real3 diffuse, real3 specular,
                                     real m, bool normalizedLambert) {
  real NoL = dot(N, L);
  real3 reflected = diffuse * Fd_Lambert(NoL, normalizedLambert);
  // As in BlinnPhong_PerLight: S = 0 has no lobe.
  if (specular.x + specular.y + specular.z > 0.0) {
    reflected = reflected + specular * Fs_Phong(NoL, dot(Reflect_Mirror(N, V), L), m);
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

