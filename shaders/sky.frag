#version 450
#extension GL_GOOGLE_include_directive : require
// The environment in the direction of the ray through this pixel (environment.h); alpha 0:
// background.
#include "shadelab/frame.glsl"

layout(location = 0) noperspective in vec2 vNdc;
layout(location = 0) out vec4 outColor;

void main() {
  vec4 nearH = frame.invViewProj * vec4(vNdc, 0.0, 1.0);
  vec4 farH = frame.invViewProj * vec4(vNdc, 1.0, 1.0);
  vec3 dir = safeNormalize(vec3(farH) / farH.w - vec3(nearH) / nearH.w, vec3(0.0, 0.0, -1.0));
  outColor = displayed(vec4(environmentRadiance(dir), 0.0));
}
