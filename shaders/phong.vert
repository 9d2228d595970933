#version 450
#extension GL_GOOGLE_include_directive : require
// Phong shading, vertex stage: world position and normal, interpolated to the fragments; for
// textured materials the transformed UV, or the proxy-frame position for per-fragment mapping.
#include "shadelab/frame.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 0) out vec3 vPosition;
layout(location = 1) out vec3 vNormal;
layout(location = 2) out vec2 vUv;
layout(location = 3) out vec3 vProxy;
layout(location = 4) flat out vec4 vUvRow0;
layout(location = 5) flat out vec4 vUvRow1;

void main() {
  GpuObject obj = objects[drawObject(push)];
  vPosition = toWorldPoint(obj.model, inPosition);
  vNormal = toWorldNormal(objectNormalMatrix(obj), inNormal);
  vUv = textureMode == kTextureMesh ? transformUv(obj.uvRow0, obj.uvRow1, inUv) : vec2(0.0);
  vProxy = textureMode == kTextureProxy ? vec3(obj.proxyFromObject * vec4(inPosition, 1.0))
                                        : vec3(0.0);
  vUvRow0 = obj.uvRow0;
  vUvRow1 = obj.uvRow1;
  gl_Position = frame.viewProj * vec4(vPosition, 1.0);
}
