// crossray's shared shading source, part 3 of 4: materials, their maps and the per-light term
// of each material model. The rules of the shared source are at the top of brdf_terms.glsl.

// Material models: the per-light term Material_PerLight evaluates. kModelMetallicRoughness
// (glTF 2.0) exists only before Material_Apply, which converts it to kModelCookTorrance;
// kModelGltfMetallicRoughness is glTF's own BRDF for the same parameters.
const int kModelBlinnPhong = 0;               // (7.28)
const int kModelCookTorrance = 1;             // isotropic Beckmann distribution (7.71, 7.81)
const int kModelCookTorranceAnisotropic = 2;  // anisotropic one (7.72), m_x along the tangent
const int kModelMetallicRoughness = 3;        // glTF's, mapped by MetallicRoughness_ToCookTorrance
const int kModelPhong = 4;                    // (7.7) in place of Blinn's (7.8) in (7.28)
const int kModelGltfMetallicRoughness = 5;    // the glTF spec's BRDF (its Appendix B)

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

// The tangent a material's per-light term takes: the anisotropic distribution's x axis
// (TangentFrameX at the precision of the including side); the other models ignore it.
CROSSRAY_SHARED real3 Material_Tangent(int model, real3 tangent, real3 N) {
  if (model == kModelCookTorranceAnisotropic) return TangentFrameX(tangent, N, kParallelThreshold);
  return tangent;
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

// The maps that move the shading normal, as sampled at one point: a normal map wins over a
// height map (7.29-7.40).
struct NormalMaps {
  bool hasNormalMap;
  real3 normalTexel;  // the normal map's texel
  real normalScale;   // glTF's normalTexture.scale
  bool hasHeightMap;
  real4 heights;      // the height map one level-0 texel away: (s+, s-, t+, t-)
  real bumpScale;     // a of (7.29)
};

// The shading normal after the maps: N, the interpolated normal on the viewer's side, in the
// frame of the tangent with handedness `sign` (7.37-7.40); N itself without either map.
CROSSRAY_SHARED real3 NormalMaps_Apply(NormalMaps maps, real3 tangent, real sign, real3 N) {
  if (maps.hasNormalMap) {
    real3 n = NormalMap_Decode(maps.normalTexel, maps.normalScale);
    return TangentSpace_ToWorld(n, tangent, sign, N, kParallelThreshold);
  }
  if (maps.hasHeightMap) {
    real3 n = BumpMap_Normal(maps.heights.x, maps.heights.y, maps.heights.z, maps.heights.w,
                             maps.bumpScale);
    return TangentSpace_ToWorld(n, tangent, sign, N, kParallelThreshold);
  }
  return N;
}

// A material's own parameters, before its maps (scene/scene.hpp MaterialDesc).
struct MaterialFactors {
  int model;          // kModel*
  real3 emission;     // E (7.22)
  real3 diffuse;      // D (7.10); glTF: the base colour
  real3 specular;     // (Blinn-)Phong: S (7.7, 7.8); Cook-Torrance: reflectance giving eta (7.70)
  real shininess;     // (Blinn-)Phong exponent (7.7, 7.8)
  real mx;            // Beckmann slopes (7.71, 7.72)
  real my;
  real k;             // diffuse fraction (7.53, 7.81)
  real metallic;      // glTF metallic-roughness factors
  real roughness;
  real occlusionStrength;  // glTF occlusionTexture.strength
};

// The texels of a material's maps at one point; 1 for an absent map.
struct MaterialTexels {
  real3 diffuse;    // T (7.10); glTF base colour
  real3 gloss;      // G (7.11, 7.81)
  real3 emission;   // M (7.22)
  real3 roughness;  // Cook-Torrance: .x multiplies m_x and m_y; glTF: .y roughness, .z metallic
  real occlusion;   // glTF occlusion (R)
};

// A material at one point with its maps applied: what Material_PerLight and the shading
// equation take.
struct MaterialPoint {
  int model;         // any kModel* but kModelMetallicRoughness
  real3 emission;    // E M (7.22)
  real3 diffuse;     // D T (7.10)
  real3 specular;    // (Blinn-)Phong: S G (7.11); Cook-Torrance: the reflectance giving eta (7.70)
  real3 gloss;       // Cook-Torrance: G (7.81); (Blinn-)Phong: 1, G being in specular
  real shininess;
  real mx;
  real my;
  real k;
  real occlusion;    // multiplies the ambient term; 1 without an occlusion map
  real metallic;     // kModelGltfMetallicRoughness: metallic in [0, 1]
  real alpha;        // kModelGltfMetallicRoughness: GGX alpha = roughness^2
};

// A roughness texel of 0 would make the Beckmann D divide by 0: glTF's roughness gives a
// slope of at least kMinMappedSlope, a Cook-Torrance roughness map a factor of at least
// kMinRoughnessFactor.
const real kMinMappedSlope = 0.01;
const real kMinRoughnessFactor = 0.01;
// glTF's roughness gives a GGX alpha of at least kMinGgxAlpha (roughness 0.032): below it the
// highlight of a point light is narrower than a pixel and D overflows float.
const real kMinGgxAlpha = 0.001;

// Cook-Torrance parameters from glTF metallic-roughness ones.
struct CookTorranceParameters {
  real3 specular;  // the normal-incidence reflectance giving eta (7.70)
  real m;          // the Beckmann slope (7.71)
  real k;          // the diffuse fraction (7.81)
};

// The book mapping of metallic-roughness (docs/gltf.md), the default: metallic and
// roughness (factor times texel) clamped to [0, 1]; S = mix(0.04, base colour, metallic),
// m = max(roughness^2, 0.01), k = (1 - metallic) / 2; the base colour is D.
CROSSRAY_SHARED CookTorranceParameters MetallicRoughness_ToCookTorrance(real3 baseColor,
                                                                        real metallic,
                                                                        real roughness) {
  real metal = clamp(metallic, 0.0, 1.0);
  real rough = clamp(roughness, 0.0, 1.0);
  CookTorranceParameters c;
  c.specular = (1.0 - metal) * real3(kDielectricReflectance) + metal * baseColor;
  c.m = max(rough * rough, kMinMappedSlope);
  c.k = 0.5 * (1.0 - metal);
  return c;
}

// Applies the maps to a material: D T, E M, occlusion; Blinn-Phong's and Phong's S G (7.11)
// with the gloss factor 1; a Cook-Torrance roughness texel's .x times both slopes; glTF
// metallic-roughness converted to isotropic Cook-Torrance by MetallicRoughness_ToCookTorrance,
// or kept for the glTF BRDF with its texel-times-factor metallic and alpha = roughness^2.
CROSSRAY_SHARED MaterialPoint Material_Apply(MaterialFactors f, MaterialTexels t) {
  MaterialPoint p;
  p.model = f.model;
  p.emission = f.emission * t.emission;
  p.diffuse = f.diffuse * t.diffuse;
  p.specular = f.specular;
  p.gloss = t.gloss;
  p.shininess = f.shininess;
  p.mx = f.mx;
  p.my = f.my;
  p.k = f.k;
  // glTF's occlusion 1 + strength (R - 1), as s R + (1 - s): exactly R at strength 1.
  p.occlusion = f.occlusionStrength * t.occlusion + (1.0 - f.occlusionStrength);
  p.metallic = 0.0;
  p.alpha = 1.0;
  if (f.model == kModelBlinnPhong || f.model == kModelPhong) {
    p.specular = f.specular * t.gloss;
    p.gloss = real3(1.0);
  } else if (f.model == kModelMetallicRoughness) {
    CookTorranceParameters c = MetallicRoughness_ToCookTorrance(
        p.diffuse, f.metallic * t.roughness.z, f.roughness * t.roughness.y);
    p.model = kModelCookTorrance;
    p.specular = c.specular;
    p.mx = c.m;
    p.my = c.m;
    p.k = c.k;
  } else if (f.model == kModelGltfMetallicRoughness) {
    real rough = clamp(f.roughness * t.roughness.y, 0.0, 1.0);
    p.metallic = clamp(f.metallic * t.roughness.z, 0.0, 1.0);
    p.alpha = max(rough * rough, kMinGgxAlpha);
  } else {
    real factor = max(t.roughness.x, kMinRoughnessFactor);
    p.mx = f.mx * factor;
    p.my = f.my * factor;
  }
  return p;
}

// The per-light term of a material at one point (the CONVENTION at the top of
// brdf_terms.glsl), T the tangent Material_Tangent gives.
CROSSRAY_SHARED real3 Material_PerLight(MaterialPoint m, real3 N, real3 T, real3 L, real3 V,
                                        bool normalizedLambert) {
  if (m.model == kModelBlinnPhong) {
    return BlinnPhong_PerLight(N, L, V, m.diffuse, m.specular, m.shininess, normalizedLambert);
  }
  if (m.model == kModelPhong) {
    return Phong_PerLight(N, L, V, m.diffuse, m.specular, m.shininess, normalizedLambert);
  }
  if (m.model == kModelGltfMetallicRoughness) {
    return GltfMetallicRoughness_PerLight(N, L, V, m.diffuse, m.metallic, m.alpha);
  }
  real3 eta = eta_FromSpecular(m.specular);
  if (m.model == kModelCookTorrance) {
    return CookTorrance_PerLight(N, L, V, m.diffuse, m.gloss, eta, m.mx, m.k, normalizedLambert);
  }
  return CookTorranceAnisotropic_PerLight(N, T, L, V, m.diffuse, m.gloss, eta, m.mx, m.my, m.k,
                                          normalizedLambert);
}

// glTF's alpha mask (alphaMode MASK): a point is there when its alpha, the material's factor
// times the base-colour map's texel alpha (1 without a map), reaches the cutoff.
CROSSRAY_SHARED bool AlphaMask_Admits(real alpha, real texelAlpha, real cutoff) {
  return alpha * texelAlpha >= cutoff;
}
