#version 450
#extension GL_GOOGLE_include_directive : require
// The shadow pass: every object's triangles seen from one shadow view (drawShadowView), depth
// only. Both faces are drawn, so open meshes (planes) cast shadows from either side.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 0) out vec3 vWorld;

void main() {
  vWorld = toWorldPoint(objects[drawObject(push)].model, inPosition);
  gl_Position = shadowViews[drawShadowView(push)].viewProj * vec4(vWorld, 1.0);
}
