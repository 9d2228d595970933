#ifndef SHADELAB_NEGATIVE_CONTROLS_GLSL
#define SHADELAB_NEGATIVE_CONTROLS_GLSL
// TEST-ONLY. The guards of shadelab/guards.h (and, in the fragment stages, the per-fragment
// centroid mapping of shadelab/mapping.h) defined again, each able to drop its guard by a bit of
// the specialization constant kSpecNaive (negative_controls.h): the hard-case checker's negative
// controls (docs/robustness.md). frame.glsl includes this only when SL_NEGATIVE_CONTROLS is
// defined, i.e. in the control SPIR-V (*.controls.spv) that the renderer loads for pipelines
// with naive bits; production shaders never see it.
//
// The production functions are included here under other names (the #defines below), so each
// control wraps the guarded function it replaces; the model headers included after this call the
// controls by the production names. With every bit clear a control is its production function.
#include "controls/negative_controls.h"

layout(constant_id = kSpecNaive) const uint naiveFlags = 0u;

#define specularPower guardedSpecularPower
#define facingSelect guardedFacingSelect
#define clampAttenuationDenominator guardedAttenuationDenominator
#define clampLightDistance2 guardedLightDistance2
#define renormalizeInterpolated guardedRenormalizeInterpolated
#define clampInterpolatedColor guardedClampInterpolatedColor
#include "shadelab/guards.h"
#undef specularPower
#undef facingSelect
#undef clampAttenuationDenominator
#undef clampLightDistance2
#undef renormalizeInterpolated
#undef clampInterpolatedColor

// kNaiveUnguardedPow, the textbook form: pow of any base (NaN for r·o < 0), and a light behind
// the surface is not selected away, so its specular term reaches the unlit side.
float specularPower(float base, float shininess, uint compiled) {
  if ((naiveFlags & kNaiveUnguardedPow) != 0u) return pow(base, shininess);
  return guardedSpecularPower(base, shininess, compiled);
}
float facingSelect(float ndotl, float f) {
  if ((naiveFlags & kNaiveUnguardedPow) != 0u) return f;
  return guardedFacingSelect(ndotl, f);
}

// kNaiveNoDistanceClamp: 1/(a + b·d + c·d²) and d as they are, so a light on the surface gives
// f = 1/d² without bound.
float clampAttenuationDenominator(float denominator) {
  if ((naiveFlags & kNaiveNoDistanceClamp) != 0u) return denominator;
  return guardedAttenuationDenominator(denominator);
}
float clampLightDistance2(float d2) {
  if ((naiveFlags & kNaiveNoDistanceClamp) != 0u) return d2;
  return guardedLightDistance2(d2);
}

// kNaiveNoRenormalize: Phong with the interpolated normal as it is (shorter than unit inside a
// triangle, so the highlight is too dim).
vec3 renormalizeInterpolated(vec3 interpolated, vec3 fallback) {
  if ((naiveFlags & kNaiveNoRenormalize) != 0u) return interpolated;
  return guardedRenormalizeInterpolated(interpolated, fallback);
}

// kNaiveNoInterpolantClamp: Gouraud's interpolated colour as the rasteriser returns it, which
// undershoots 0 across a triangle whose vertex colours span orders of magnitude.
vec3 clampInterpolatedColor(vec3 c) {
  if ((naiveFlags & kNaiveNoInterpolantClamp) != 0u) return c;
  return guardedClampInterpolatedColor(c);
}

// kNaiveModelMatrixNormals: normals taken to world space by the model matrix itself, which keeps
// them perpendicular to the surface only under rotations and uniform scales (frame.glsl has the
// production objectNormalMatrix).
mat4 objectNormalMatrix(GpuObject obj) {
  if ((naiveFlags & kNaiveModelMatrixNormals) != 0u) return obj.model;
  return obj.normalMatrix;
}

// kNaiveHalfRangeAngle, fragment stages only (texture.glsl; flat shading's compute pass keeps the
// guarded mapping): the lecture's u = acos(x/r)/2π covers half the circle, so the back half of a
// cylinder or sphere mirrors the front.
#ifdef SL_FRAGMENT_STAGE
#define centroidUv guardedCentroidUv
#include "shadelab/mapping.h"
#undef centroidUv
vec2 centroidUv(uint proxy, vec3 q) {
  vec2 uv = guardedCentroidUv(proxy, q);
  if ((naiveFlags & kNaiveHalfRangeAngle) != 0u && proxy != kProxyPlane)
    uv.x = acos(clamp(q.x / length(q.xz), -1.0, 1.0)) / (2.0 * kMappingPi);
  return uv;
}
#endif

#endif
