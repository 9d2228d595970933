#version 450
#extension GL_GOOGLE_include_directive : require
// The shadow pass: every object's triangles seen from one shadow view (push.object.z), depth
// only. Both faces are drawn, so open meshes (planes) cast shadows from either side.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 0) out vec3 vWorld;

void main() {
  vWorld = toWorldPoint(objects[push.object.x].model, inPosition);
  gl_Position = shadowViews[push.object.z].viewProj * vec4(vWorld, 1.0);
}
