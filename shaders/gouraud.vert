#version 450
#extension GL_GOOGLE_include_directive : require
// Gouraud shading: the reflection model per vertex with the vertex normal; colours interpolated.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 0) out vec3 vColor;

void main() {
  GpuObject obj = objects[push.object.x];
  vec3 p = toWorldPoint(obj.model, inPosition);
  vec3 n = toWorldNormal(obj.normalMatrix, inNormal);
  vColor = shadeSurface(push.material, p, n, vec3(frame.eye));
  gl_Position = frame.viewProj * vec4(p, 1.0);
}
