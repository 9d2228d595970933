#version 450
#extension GL_GOOGLE_include_directive : require
// Phong shading: the interpolated normal renormalised and the reflection model per fragment.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 0) out vec4 outColor;

void main() {
  vec3 eye = vec3(frame.eye);
  vec3 n = fragmentNormal(vNormal, vPosition, eye);
  outColor = vec4(shadeSurface(push.material, vPosition, n, eye), 1.0);
}
