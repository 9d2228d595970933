#version 450
#extension GL_GOOGLE_include_directive : require
// The shadow pass: stores the distance from the light (GpuShadowView) rather than the
// projection's depth, so that perspective views keep linear precision and a bias in scene units
// means the same at every distance; shadow.glsl compares against the same quantity.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 vWorld;

void main() {
  GpuShadowView view = shadowViews[drawShadowView(push)];
  vec3 rel = vWorld - vec3(view.origin);
  float distance = shadowViewIsPerspective(view) ? length(rel) : dot(rel, vec3(view.axis));
  gl_FragDepth = clamp(distance * shadowViewDepthScale(view), 0.0, 1.0);
}
