#version 450
#extension GL_GOOGLE_include_directive : require
// Flat shading, step 1: the reflection model once per triangle, at its centroid with its face
// normal (both precomputed in object space, independent of vertex order). Runs before the draw.
#include "shadelab/frame.glsl"

layout(local_size_x = kFlatWorkgroupSize) in;

layout(set = 0, binding = kBindingFaces, std430) readonly buffer FaceBlock { GpuFace faces[]; };
layout(set = 0, binding = kBindingFaceColors, std430) writeonly buffer FaceColorBlock { vec4 faceColors[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.object.y) return;
  GpuObject obj = objects[push.object.x];
  uint face = obj.offsets.x + i;
  vec3 p = toWorldPoint(obj.model, vec3(faces[face].center));
  vec3 n = toWorldNormal(obj.normalMatrix, vec3(faces[face].normal));
  faceColors[face] = vec4(shadeSurface(push.material, p, n, vec3(frame.eye)), 1.0);
}
