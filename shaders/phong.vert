#version 450
#extension GL_GOOGLE_include_directive : require
// Phong shading, vertex stage: world position and normal, interpolated to the fragments.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 0) out vec3 vPosition;
layout(location = 1) out vec3 vNormal;

void main() {
  GpuObject obj = objects[push.object.x];
  vPosition = toWorldPoint(obj.model, inPosition);
  vNormal = toWorldNormal(obj.normalMatrix, inNormal);
  gl_Position = frame.viewProj * vec4(vPosition, 1.0);
}
