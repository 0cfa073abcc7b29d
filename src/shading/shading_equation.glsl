// crossray's shared shading source, part 4 of 4: the standard shading equation (7.28),
//     K = E M + D T A (times the occlusion map) + sum over lights i of C_i X_i,
// X_i the material's per-light term (Material_PerLight). The rules of the shared source are at
// the top of brdf_terms.glsl. Each pipeline visits the lights itself, because each tests
// shadows its own way (shadow rays, shadow maps); per light it calls Light_At, Light_Skipped,
// its shadow test, then ShadingEquation_AddLight.

// The surface point as the shading equation sees it.
struct SurfaceFrame {
  real3 N;        // unit shading normal on the viewer's side, after the normal or height map
  real3 V;        // unit, toward the viewer
  real3 tangent;  // the surface's tangent (the direction of increasing s, 7.40), any length
};

// The terms of (7.28) that need no light: the emission E M and the ambient term D T A,
// times the occlusion map.
CROSSRAY_SHARED real3 ShadingEquation_Unlit(MaterialPoint m, real3 ambient) {
  return m.emission + m.occlusion * m.diffuse * ambient;
}

// `sum` plus light i's term of (7.28), C_i X_i, for a light Light_Skipped keeps that reaches
// the point (its shadow test passed). The ray tracer sums the lights from 0 and then adds the
// unlit terms, the raster path sums them onto the unlit terms: the order each pipeline's
// floating-point results were always computed in.
CROSSRAY_SHARED real3 ShadingEquation_AddLight(real3 sum, MaterialPoint m, SurfaceFrame f,
                                               LightSample s, bool normalizedLambert) {
  real3 T = Material_Tangent(m.model, f.tangent, f.N);
  real3 reflected = Material_PerLight(m, f.N, T, s.L, f.V, normalizedLambert);
  return sum + s.color * reflected;
}
