#ifndef SHADELAB_GUARDS_H
#define SHADELAB_GUARDS_H
// The guards of the reflection model: where the lecture's formulas are undefined or unbounded
// (pow of a negative base, a light on the surface, a light behind it, a normal that interpolation
// cancels), each written once as a named function that lighting.h and surface.h call, so that
// the model reads like the lecture and docs/robustness.md can name each guard. Same common
// GLSL/C++ subset and includer macros as lighting.h, which includes this first.
//
// The hard-case checker's negative controls drop these guards one at a time: the test-only
// header controls/negative_controls.glsl defines the same functions again around these, and only
// the control SPIR-V (*.controls.spv, built with -DSL_NEGATIVE_CONTROLS) includes it.
#ifndef SL_FN
#define SL_FN
#define real float
#endif

// Distances below this (scene units) are treated as this: a light exactly on the surface stays
// finite. Attenuation denominators are clamped to at least kMinAttenuationDenominator.
const real kMinLightDistance = real(1e-4);
const real kMinAttenuationDenominator = real(1e-8);

// v / |v|, or `fallback` when |v|² is too small to normalise (zero or cancelling normals, the eye
// on the surface).
SL_FN vec3 safeNormalize(vec3 v, vec3 fallback) {
  real len2 = dot(v, v);
  return len2 > real(1e-20) ? v * inversesqrt(len2) : fallback;
}

// b^e by repeated squaring. With e a constant the loop folds to the few multiplies e's bits need
// (5 for e = 32), where pow's exp2(e·log2 b) costs lavapipe a quarter of Phong's lighting.
// Within a few ulps of pow for b in (0, 1].
SL_FN real powInteger(real b, uint e) {
  real r = real(1);
  for (uint k = 0u; k < 8u; ++k) {
    if (((e >> k) & 1u) != 0u) r *= b;
    b *= b;
  }
  return r;
}

// base^α for the specular term. base ≤ 0 gives 0 (no pow of a negative: NaN); α = 0 gives 1 where
// base > 0 and 0 elsewhere (no 0^0); base is clamped to 1 so that |n| > 1 cannot overshoot.
// `compiled` is compiledShininess(α) (lighting.h), or kShininessAtRunTime.
SL_FN real specularPower(real base, real shininess, uint compiled) {
  real b = min(base, real(1));
  if (compiled != kShininessAtRunTime) return b > real(0) ? powInteger(b, compiled) : real(0);
  // min: Vulkan allows pow(b < 1, huge α) to exceed 1 by 2^(α·2⁻²¹) (1.0033 at α = 1e4).
  return b > real(0) ? min(pow(b, shininess), real(1)) : real(0);
}

// A light's factor f where the light is in front of the surface (n·l > 0), else 0: a light
// behind the surface adds neither diffuse nor specular light (no highlight on the unlit side).
SL_FN real facingSelect(real ndotl, real f) { return ndotl > real(0) ? f : real(0); }

// The attenuation denominator a + b·d + c·d², kept away from 0 (a = b = 0 at d → 0).
SL_FN real clampAttenuationDenominator(real denominator) {
  return max(denominator, kMinAttenuationDenominator);
}

// The squared distance to a light, at least kMinLightDistance².
SL_FN real clampLightDistance2(real d2) {
  return max(d2, kMinLightDistance * kMinLightDistance);
}

// A colour interpolated across a triangle from non-negative vertex colours (Gouraud), clamped to
// the range its exact value has: the rasteriser's interpolation is not a convex combination in
// float and undershoots 0 across steep triangles (docs/robustness.md, "Found").
SL_FN vec3 clampInterpolatedColor(vec3 c) { return max(c, vec3(real(0))); }

// The interpolated normal renormalised, or `fallback` where interpolation cancels it.
SL_FN vec3 renormalizeInterpolated(vec3 interpolated, vec3 fallback) {
  return safeNormalize(interpolated, fallback);
}

#endif
