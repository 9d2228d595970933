#ifndef SHADELAB_SURFACE_H
#define SHADELAB_SURFACE_H
// Object space -> world space for points and normals, shared by the shaders and the CPU reference
// (same common GLSL/C++ subset and includer macros as lighting.h, which must come first).

SL_FN vec3 toWorldPoint(mat4 model, vec3 p) { return vec3(model * vec4(p, real(1))); }

// normalMatrix holds the inverse-transpose of the model's upper 3×3 (GpuObject). An object-space
// unit normal stays non-zero under it, so the fallback only guards denormal collapse.
SL_FN vec3 toWorldNormal(mat4 normalMatrix, vec3 n) {
  return safeNormalize(mat3(normalMatrix) * n, n);
}

// Phong shading's per-fragment normal: the interpolated normal renormalised. Where interpolation
// cancels it (a welded double-sided sheet, a cone apex), the surface is taken to face the eye.
SL_FN vec3 fragmentNormal(vec3 interpolated, vec3 p, vec3 eye) {
  return renormalizeInterpolated(interpolated,
                                 safeNormalize(eye - p, vec3(real(0), real(0), real(1))));
}

#endif
