#ifndef SHADELAB_LIGHTING_H
#define SHADELAB_LIGHTING_H
// The reflection model, written once and compiled both as GLSL (the three pipelines) and as C++
// (the CPU reference, engine/shading/lighting.h). It uses only the common subset of GLSL and GLM:
// value parameters, `real(x)` literals, built-ins GLM names the same, no swizzles.
//
//   I = Σ_lights [ ka·Ia + f·spot·(kd·Id·max(l·n, 0) + ks·Is·(r·o)^α) ],  r = 2n(l·n) − l
//
// All vectors are in world space. n: unit surface normal; o: unit vector from the surface point to
// the eye; l: unit vector from the surface point to the light. Every edge case that GLSL leaves
// undefined is defined here with selects, never by multiplying with a mask (NaN·0 = NaN); see
// docs/robustness.md.
//
// The includer provides:
//   SL_FN              function prefix (`inline` in C++, empty in GLSL)
//   real               the scalar type (float in GLSL; float or double in C++)
//   SL_LIGHTS_PARAMS   extra parameters of shadeLights (empty in GLSL, the frame in C++)
//   SL_LIGHT(i)        the i-th GpuLight
//   SL_NUM_AMBIENT, SL_NUM_DIRECTIONAL, SL_NUM_POINT, SL_NUM_SPOT   light counts per type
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

// base^α for the specular term. base ≤ 0 gives 0 (no pow of a negative: NaN); α = 0 gives 1 where
// base > 0 and 0 elsewhere (no 0^0); base is clamped to 1 so that |n| > 1 cannot overshoot.
SL_FN real specularPower(real base, real shininess) {
  real b = clamp(base, real(0), real(1));
  return b > real(0) ? pow(b, shininess) : real(0);
}

SL_FN vec3 ambientTerm(GpuMaterial m, GpuLight light) {
  return vec3(m.ambient) * vec3(light.ambient);
}

// kd·Id·max(l·n, 0) + ks·Is·spec; the specular term is 0 where the light is behind the surface.
SL_FN vec3 diffuseSpecular(GpuMaterial m, GpuLight light, vec3 n, vec3 l, vec3 o) {
  real ndotl = dot(n, l);
  real base;
  if (m.diffuse.w == real(kSpecularBlinn)) {
    base = dot(n, safeNormalize(l + o, n));
  } else {
    vec3 r = real(2) * ndotl * n - l;
    base = dot(r, o);
  }
  real spec = ndotl > real(0) ? specularPower(base, m.ambient.w) : real(0);
  return vec3(m.diffuse) * vec3(light.diffuse) * max(ndotl, real(0)) +
         vec3(m.specular) * vec3(light.specular) * spec;
}

// f = 1/(a + b·d + c·d²), the denominator clamped away from 0 (a = b = 0 at d → 0).
SL_FN real attenuationFactor(GpuLight light, real d) {
  real a = light.attenuation.x;
  real b = light.attenuation.y;
  real c = light.attenuation.z;
  return real(1) / max(a + d * (b + d * c), kMinAttenuationDenominator);
}

// Spot factor for the unit direction l towards the light: 0 outside the cone (hard cutoff at
// direction.w = cos(cutoff)), cos^e of the angle from the axis inside it (1 when e = 0).
SL_FN real spotFactor(GpuLight light, vec3 l) {
  real spotDot = dot(-l, vec3(light.direction));
  real e = light.ambient.w;
  real falloff = e > real(0) ? (spotDot > real(0) ? pow(min(spotDot, real(1)), e) : real(0)) : real(1);
  return spotDot >= light.direction.w ? falloff : real(0);
}

SL_FN vec3 shadeDirectional(GpuMaterial m, GpuLight light, vec3 n, vec3 o) {
  vec3 l = -vec3(light.direction);
  return ambientTerm(m, light) + diffuseSpecular(m, light, n, l, o);
}

// Point and spot lights share this: `spot` selects the cone test.
SL_FN vec3 shadeLocal(GpuMaterial m, GpuLight light, vec3 p, vec3 n, vec3 o, bool spot) {
  vec3 toLight = vec3(light.position) - p;
  real d2 = max(dot(toLight, toLight), kMinLightDistance * kMinLightDistance);
  real invD = inversesqrt(d2);
  vec3 l = toLight * invD;
  real d = d2 * invD;
  real f = attenuationFactor(light, d);
  if (spot) f *= spotFactor(light, l);
  return ambientTerm(m, light) + f * diffuseSpecular(m, light, n, l, o);
}

// The whole model at surface point p (world space) with unit normal n, seen from `eye`.
// Lights are summed in array order, by type.
SL_FN vec3 shadeLights(GpuMaterial m, vec3 p, vec3 n, vec3 eye SL_LIGHTS_PARAMS) {
  vec3 o = safeNormalize(eye - p, n);
  vec3 c = vec3(real(0));
  uint first = 0u;
  for (uint i = 0u; i < SL_NUM_AMBIENT; ++i) c += ambientTerm(m, SL_LIGHT(first + i));
  first += SL_NUM_AMBIENT;
  for (uint i = 0u; i < SL_NUM_DIRECTIONAL; ++i) c += shadeDirectional(m, SL_LIGHT(first + i), n, o);
  first += SL_NUM_DIRECTIONAL;
  for (uint i = 0u; i < SL_NUM_POINT; ++i) c += shadeLocal(m, SL_LIGHT(first + i), p, n, o, false);
  first += SL_NUM_POINT;
  for (uint i = 0u; i < SL_NUM_SPOT; ++i) c += shadeLocal(m, SL_LIGHT(first + i), p, n, o, true);
  return c;
}

#endif
