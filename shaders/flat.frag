#version 450
#extension GL_GOOGLE_include_directive : require
// The triangle's colour from the flat-shading compute pass, through the target's display
// transform (frame.glsl displayed).
#include "shadelab/frame.glsl"

layout(location = 0) flat in vec3 vColor;
layout(location = 0) out vec4 outColor;

void main() { outColor = displayed(vec4(vColor, 1.0)); }
