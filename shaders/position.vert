#version 450
#extension GL_GOOGLE_include_directive : require
// Position only: the constant-colour floor of the benchmarks.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;

void main() { gl_Position = clipPosition(objects[drawObject(push)].model, inPosition); }
