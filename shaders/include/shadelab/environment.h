#ifndef SHADELAB_ENVIRONMENT_H
#define SHADELAB_ENVIRONMENT_H
// Environment mapping, written once for GLSL and C++ like lighting.h (and included after it):
// a procedural sky, mirror reflection and single-interface refraction of it.
//
// The sky's radiance in world direction d (unit): from the horizon colour at d.y = 0 linearly to
// the zenith at d.y = 1, and to the ground colour at d.y = −1.
//
// A material with effects (GpuMaterial.effects) mixes the environment into the lit colour:
//   c ← mix(c, sky(t), kt)        t = refract(v, n, 1/ior): the view ray bent into the surface;
//                                 total internal reflection (ior < 1 at grazing angles) takes the
//                                 mirror direction r instead, so refraction never yields NaN;
//   c ← mix(c, sky(r), kr·F)      r = reflect(v, n), F = 1, or Schlick's F0 + (1 − F0)(1 − n·o)^5
//                                 with F0 = ((ior − 1)/(ior + 1))² when Fresnel is on;
// v = −o is the view ray. The environment is seen directly: no interreflection, no second
// refracting interface (the ray leaves into the sky), and lights do not occlude it.
//
// The includer also provides
//   SL_ENVIRONMENT_ON(m)   whether material m mixes the environment in (a specialization
//                          constant in GLSL: pipelines without effects hold none of this code)
//   SL_ENVIRONMENT         the GpuEnvironment;  SL_LIGHTS_ARGS  the arguments for SL_LIGHTS_PARAMS
//   SL_ENVIRONMENT_IMAGE(uv)  the image environment's linear RGB at uv (environmentRadiance)
// and GLSL's two-argument atan(y, x) (C++: atan2).

SL_FN vec3 skyRadiance(GpuEnvironment env, vec3 d) {
  real y = clamp(d.y, real(-1), real(1));
  return y >= real(0) ? mix(vec3(env.horizon), vec3(env.zenith), y)
                      : mix(vec3(env.horizon), vec3(env.ground), -y);
}

// Image environments: an equirectangular (latitude-longitude) image. Direction d maps to
// u = 0.5 + atan(d.x, −d.z)/2π (u = 0.5 looking down −z, growing towards +x) and v = θ/π with
// θ = atan(ρ, d.y) the angle from +y (v = 0 at the top row, the zenith). atan(ρ, y) needs no
// clamp and is exact at the poles; straight up and down u is 0.5 by definition (never
// atan(0, 0)). The image is sampled from its base level, bilinearly, repeating in u.
SL_FN vec2 equirectUv(vec3 d) {
  real rho = sqrt(d.x * d.x + d.z * d.z);
  real u = rho > real(1e-20) ? real(0.5) + atan(d.x, -d.z) / real(6.283185307179586) : real(0.5);
  real v = atan(rho, d.y) / real(3.141592653589793);
  return vec2(u, v);
}

// What the environment sends from direction d: the procedural sky, or the image scaled by its
// intensity. The includer's SL_ENVIRONMENT_IMAGE(uv) samples the image.
SL_FN vec3 environmentRadiance(vec3 d SL_LIGHTS_PARAMS) {
  GpuEnvironment env = SL_ENVIRONMENT;
  if (environmentIsImage(env))
    return SL_ENVIRONMENT_IMAGE(equirectUv(d)) * environmentImageScale(env);
  return skyRadiance(env, d);
}

SL_FN vec3 applyEnvironment(GpuMaterial m, vec3 n, vec3 o, vec3 c SL_LIGHTS_PARAMS) {
  vec3 v = -o;
  vec3 r = reflect(v, n);
  real ior = max(materialIor(m), real(1e-3));
  vec3 t = refract(v, n, real(1) / ior);
  // refract returns the zero vector on total internal reflection.
  vec3 refracted = dot(t, t) > real(0) ? environmentRadiance(safeNormalize(t, r) SL_LIGHTS_ARGS)
                                       : environmentRadiance(r SL_LIGHTS_ARGS);
  c = mix(c, refracted, materialRefract(m));
  real f0 = (ior - real(1)) / (ior + real(1));
  f0 = f0 * f0;
  real cosine = clamp(dot(n, o), real(0), real(1));
  real k = real(1) - cosine;
  real schlick = f0 + (real(1) - f0) * (k * k * k * k * k);
  real kr = materialReflect(m) * (materialFresnel(m) ? schlick : real(1));
  return mix(c, environmentRadiance(r SL_LIGHTS_ARGS), kr);
}

// Everything the surface returns: the lights (lighting.h), then the environment where it is on.
SL_FN vec3 shadeSurface(GpuMaterial m, vec3 p, vec3 n, vec3 eye SL_LIGHTS_PARAMS) {
  vec3 c = shadeLights(m, p, n, eye SL_LIGHTS_ARGS);
  if (SL_ENVIRONMENT_ON(m)) c = applyEnvironment(m, n, safeNormalize(eye - p, n), c SL_LIGHTS_ARGS);
  return c;
}

// The same split into the part a texture modulates and the rest (for Gouraud shading: colour =
// modulated·texel + added). The environment mix c -> c·g + h is affine in c, so it splits exactly:
// the modulated part is scaled by g, and h joins the added part.
SL_FN SurfaceTerms shadeSurfaceTerms(GpuMaterial m, vec3 p, vec3 n, vec3 eye SL_LIGHTS_PARAMS) {
  SurfaceTerms t = shadeLightTerms(m, p, n, eye SL_LIGHTS_ARGS);
  if (SL_ENVIRONMENT_ON(m)) {
    vec3 o = safeNormalize(eye - p, n);
    vec3 h = applyEnvironment(m, n, o, vec3(real(0)) SL_LIGHTS_ARGS);
    vec3 g = applyEnvironment(m, n, o, vec3(real(1)) SL_LIGHTS_ARGS) - h;
    t.modulated = t.modulated * g;
    t.added = applyEnvironment(m, n, o, t.added SL_LIGHTS_ARGS);
  }
  return t;
}

#endif
