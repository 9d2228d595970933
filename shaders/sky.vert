#version 450
#extension GL_GOOGLE_include_directive : require
// The sky pass: one triangle covering the screen at the far plane (depth 1), drawn after the
// objects with depth test LESS_OR_EQUAL, so the sky is shaded only where no object is.
#include "shadelab/frame.glsl"

layout(location = 0) noperspective out vec2 vNdc;

void main() {
  vec2 ndc = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
  vNdc = ndc;
  gl_Position = vec4(ndc, 1.0, 1.0);
}
