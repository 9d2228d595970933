#version 450
#extension GL_GOOGLE_include_directive : require
// Flat shading, step 2: every pixel of a triangle takes the colour computed for it.
#include "shadelab/frame.glsl"

layout(set = 0, binding = kBindingFaceColors, std430) readonly buffer FaceColorBlock { vec4 faceColors[]; };

layout(location = 0) out vec4 outColor;

void main() {
  uint face = objects[push.objectIndex].offsets.x + uint(gl_PrimitiveID);
  outColor = vec4(vec3(faceColors[face]), 1.0);
}
