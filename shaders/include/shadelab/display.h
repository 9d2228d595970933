#ifndef SHADELAB_DISPLAY_H
#define SHADELAB_DISPLAY_H
// Display transforms: linear radiance -> a value in [0, 1] for an 8-bit image or the window,
// which the target's sRGB store (or the 8-bit writer) then encodes. Written once in the common
// GLSL/C++ subset (value parameters, no swizzles): frame.glsl applies it in the fragment
// shaders of pipelines that draw into an 8-bit target, engine/shading/display.h compiles the same
// file for the CPU (the reference's 8-bit outputs and the tests). docs/display.md gives the
// formulas and their sources. The order: linear × 2^exposure -> curve -> clamp -> sRGB encode.
#ifndef SL_FN
#define SL_FN
#define real float
#endif

// Reinhard, Stark, Shirley, Ferwerda, "Photographic Tone Reproduction for Digital Images"
// (SIGGRAPH 2002), eq. 3, L/(1 + L), applied to each channel (as three.js's
// ReinhardToneMapping does) rather than to luminance: no hue shift to undo, never above 1.
SL_FN vec3 tonemapReinhard(vec3 c) { return c / (vec3(real(1)) + c); }

// Narkowicz, "ACES Filmic Tone Mapping Curve" (blog, 2016): a rational fit of the ACES RRT+ODT,
// x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14), clamped to [0, 1] (it passes 1 near x ≈ 7.24
// and tends to 2.51/2.43). Applied as published, with no pre-scale (the post's 0.6 is exposure's).
SL_FN vec3 tonemapAces(vec3 x) {
  vec3 numerator = x * (real(2.51) * x + vec3(real(0.03)));
  vec3 denominator = x * (real(2.43) * x + vec3(real(0.59))) + vec3(real(0.14));
  return clamp(numerator / denominator, vec3(real(0)), vec3(real(1)));
}

// Khronos PBR Neutral, as the specification in KhronosGroup/ToneMapping (PBR_Neutral/README.md)
// writes it: F90 = 0.04, Ks = 0.8 − F90 (compression starts), Kd = 0.15 (desaturation speed).
// Below Ks the colour only loses the offset f; above, the peak is compressed towards 1 and the
// colour mixed towards grey of the new peak. Input non-negative.
SL_FN vec3 tonemapNeutral(vec3 c) {
  real startCompression = real(0.8) - real(0.04);
  real desaturation = real(0.15);
  real x = min(c.x, min(c.y, c.z));
  real offset = x < real(0.08) ? x - real(6.25) * x * x : real(0.04);
  c = c - vec3(offset);
  real peak = max(c.x, max(c.y, c.z));
  if (peak < startCompression) return c;
  real d = real(1) - startCompression;
  real newPeak = real(1) - d * d / (peak + d - startCompression);
  c = c * (newPeak / peak);
  real g = real(1) - real(1) / (desaturation * (peak - newPeak) + real(1));
  return mix(c, vec3(newPeak), g);
}

// `linear` (≥ 0 expected; negatives become 0) times `exposure` (2^stops per channel)
// through curve kDisplay* (config.h; not kDisplayLinear), clamped to [0, 1].
SL_FN vec3 displayTransform(vec3 linear, vec3 exposure, uint curve) {
  vec3 c = max(linear * exposure, vec3(real(0)));
  if (curve == kDisplayReinhard) c = tonemapReinhard(c);
  if (curve == kDisplayAces) c = tonemapAces(c);
  if (curve == kDisplayNeutral) c = tonemapNeutral(c);
  return clamp(c, vec3(real(0)), vec3(real(1)));
}

#endif
