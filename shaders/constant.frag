#version 450
#extension GL_GOOGLE_include_directive : require
// The cost floor of the benchmarks: the material's diffuse colour, no lighting.
#include "shadelab/frame.glsl"

layout(location = 0) out vec4 outColor;

void main() { outColor = displayed(vec4(vec3(push.material.diffuse), 1.0)); }
