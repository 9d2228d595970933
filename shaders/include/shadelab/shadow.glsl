#ifndef SHADELAB_SHADOW_GLSL
#define SHADELAB_SHADOW_GLSL
// Shadow-map lookups (GLSL only; the exact reference casts shadow rays instead). Included by
// frame.glsl before the reflection model, which calls shadowVisibility through SL_SHADOW only in
// pipelines specialised for the lights that cast shadows (frame.glsl castsShadows): a scene
// without shadows, and every light without them, has none of this code.
//
// Each view's map stores distance·shadowViewDepthScale (gpu_types.h), written by shadow.frag.
// A point is lit by a tap when its own distance, less the bias, is no farther than the stored
// one. The bias is in texels at the receiver, so it scales with the map's resolution and
// distance; the slope term grows with tan θ (θ between n and l) and with the kernel's reach,
// because a tilted receiver's depth changes by tan θ per texel across the footprint
// (docs/shadows.md: acne against peter-panning).

layout(set = 0, binding = kBindingShadows, std140) uniform ShadowBlock {
  GpuShadowView shadowViews[kMaxShadowViews];
};
layout(set = 0, binding = kBindingShadowMaps) uniform sampler2DArrayShadow shadowMaps;

// The cube face (0..5: +x, −x, +y, −y, +z, −z) whose view holds direction v.
uint cubeFace(vec3 v) {
  vec3 a = abs(v);
  if (a.x >= a.y && a.x >= a.z) return v.x > 0.0 ? 0u : 1u;
  if (a.y >= a.z) return v.y > 0.0 ? 2u : 3u;
  return v.z > 0.0 ? 4u : 5u;
}

float shadowVisibility(uint lightIndex, vec3 p, vec3 n, float ndotl) {
  // lightAt fetches only the texels read: here the one of GpuLight.shadow.
  int first = lightShadowView(lightAt(lightIndex));
  if (first < 0) return 1.0; // this light casts no shadows
  uint viewIndex = uint(first);
  GpuShadowView view = shadowViews[viewIndex];
  // Point lights (and wide spots) have six views, each a cube face: pick p's face.
  if (shadowViewIsCubeFace(view)) {
    viewIndex += cubeFace(p - vec3(view.origin));
    view = shadowViews[viewIndex];
  }
  bool perspective = shadowViewIsPerspective(view);
  float radius = shadowViewPcfRadius(view);
  float texelSize = shadowViewTexelSize(view);
  float texel = perspective ? texelSize * max(dot(p - vec3(view.origin), vec3(view.axis)), 0.0)
                            : texelSize;
  // tan θ from cos θ = n·l, capped where grazing light makes it explode (the term is then dim).
  float c = clamp(ndotl, 1e-3, 1.0);
  float sinTheta = sqrt(max(1.0 - c * c, 0.0));
  float tanTheta = min(sinTheta / c, 10.0);
  float bias =
      texel * (shadowViewBias(view) + shadowViewSlopeBias(view) * tanTheta * (radius + 1.0));
  // Normal offset: the test point moves off the surface along n by the kernel's reach times
  // sin θ (times the light's normal_offset), so that under grazing light its taps leave the
  // receiver's own footprint in the map (the texels a convex edge shares with the caster's other
  // face would darken it).
  vec3 q = p + n * (texel * (radius + 1.0) * sinTheta * shadowViewNormalOffset(view));
  vec3 rel = q - vec3(view.origin);
  float along = dot(rel, vec3(view.axis));
  float distance = perspective ? length(rel) : along;
  vec4 clip = view.viewProj * vec4(q, 1.0);
  if (!(clip.w > 0.0)) return 1.0; // behind a perspective view: outside its frustum, lit
  vec2 uv = vec2(clip) / clip.w * 0.5 + 0.5;
  float reference = clamp((distance - bias) * shadowViewDepthScale(view), 0.0, 1.0);
  vec2 texelUv = 1.0 / vec2(textureSize(shadowMaps, 0).xy);
  float sum = 0.0;
  int r = int(radius);
  // Fragment shaders use texture() (the map has one level); other stages have no implicit level
  // and use textureGrad with zero derivatives (the flat pass is a compute shader and Gouraud
  // shades in the vertex shader). On lavapipe textureGrad is the slower path.
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) {
      vec4 coord = vec4(uv + vec2(x, y) * texelUv, float(viewIndex), reference);
#ifdef SL_FRAGMENT_STAGE
      sum += texture(shadowMaps, coord);
#else
      sum += textureGrad(shadowMaps, coord, vec2(0.0), vec2(0.0));
#endif
    }
  float taps = float((2 * r + 1) * (2 * r + 1));
  return sum / taps;
}

#endif
