#ifndef SHADELAB_GPU_TYPES_H
#define SHADELAB_GPU_TYPES_H
// GPU data layouts, written once for GLSL and C++. Every struct is made of vec4/mat4/uvec4 so that
// std140 and std430 give the same offsets as C++; scalars are packed into .w. C++ includes this
// inside a namespace that aliases vec4/mat4/uvec4 to GLM (engine/abi/shared_types.h checks
// sizes and offsets with static_assert; tests/test_layout.cpp checks them against glslang).
// All positions and directions are in world space unless stated.

// A point light's model reads three vec4s (position, diffuse, specular): the attenuation rides in
// their .w. Shaders fetch lights as texels of kBindingLightTexels, one per vec4 (frame.glsl).
struct GpuLight {
  vec4 position; // xyz: position (point, spot); w: attenuation a of f = 1/(a + b·d + c·d²)
  vec4
      direction; // xyz: unit direction the light travels (directional, spot); w: cos(cutoff) (spot)
  vec4 ambient;  // rgb: Ia; w: spot exponent e (cos^e falloff inside the cone; 0 = none)
  vec4 diffuse;  // rgb: Id; w: attenuation b
  vec4 specular; // rgb: Is; w: attenuation c
  vec4 shadow;   // x: 1 + the light's first shadow view (0: no shadows); yzw: unused
};

struct GpuMaterial {
  vec4 ambient;  // rgb: ka; w: shininess α
  vec4 diffuse;  // rgb: kd; w: specular model (kSpecularPhong or kSpecularBlinn, as a float)
  vec4 specular; // rgb: ks; w: unused
  vec4 effects;  // x: reflect amount; y: refract amount; z: index of refraction; w: 1 = Schlick
                 // Fresnel on the reflection (environment.h). All 0: the material has no effects.
  vec4 emissive; // rgb: emitted radiance, added to the reflected light; w: unused
};

// The environment (environment.h): the procedural sky, a gradient from the horizon up to the
// zenith and down to the ground, or an equirectangular image. horizon.w = 1 when the scene has an
// environment, 0 when not.
struct GpuEnvironment {
  vec4 zenith;  // rgb: radiance straight up; w: 1 = an image environment (kBindingEnvironment)
  vec4 horizon; // rgb: radiance at the horizon; w: 1 = present
  vec4 ground;  // rgb: radiance straight down; w: the image's intensity scale
};

struct GpuObject {
  mat4 model;        // object -> world
  mat4 normalMatrix; // inverse-transpose of model's upper 3×3, in the upper 3×3; the rest identity
  uvec4 offsets;     // x: first face in the face buffers; y: face count; z: first index in the
                     // index buffer; w: vertex offset (added to every index)
  // Textured materials: uv' = (dot(uvRow0.xy, uv) + uvRow0.z, dot(uvRow1.xy, uv) + uvRow1.z), the
  // texture's scale, rotation and offset (TextureRef). Identity when untextured.
  vec4 uvRow0;
  vec4 uvRow1;
  mat4 proxyFromObject; // per-fragment mapping: object space -> the proxy's frame
};

// Push constants of every draw and dispatch. The material lives here rather than in the object
// buffer: lavapipe reads push constants as scalars, while a storage-buffer read per fragment costs.
struct GpuDrawConstants {
  uvec4 object; // x: object index; y: face count; zw: unused
  GpuMaterial material;
};

// One triangle for flat shading, in object space; computed on the CPU so that the result does not
// depend on the order of the triangle's vertices (engine/scene/mesh.h, computeFaces).
struct GpuFace {
  vec4 center; // xyz: the centroid ("centroid" is a GLSL keyword); w: the mean of the corners' u
  vec4 normal; // xyz: unit face normal (winding-oriented); w: the mean of the corners' v
};

// One shadow-map view: a layer of the shadow-map array, rendered from a light (shadow.glsl). The
// map stores distance·axis.w from the light: along `axis` for an orthographic view (directional
// lights), the Euclidean distance to `origin` for a perspective one (spot lights, cube faces), so
// that a bias in scene units means the same everywhere in the map.
struct GpuShadowView {
  mat4 viewProj; // world -> the view's Vulkan clip space
  vec4 origin;   // xyz: the light's position, or a point on the orthographic near plane;
                 // w: 0 = orthographic, 1 = perspective, 2 = perspective, a cube face
  vec4 axis;     // xyz: unit view direction; w: 1 / the depth range (distance -> stored depth)
  vec4 params;   // x: one texel's size in scene units (orthographic), or per unit of view depth
                 // (perspective); y: constant bias and z: slope-scaled bias, both in texels;
                 // w: PCF radius r (a (2r+1)² kernel of bilinear tests)
  vec4 offsets;  // x: normal offset, in kernel reaches (r + 1 texels) times sin θ; yzw: unused
};

struct GpuFrame {
  mat4 viewProj;     // world -> Vulkan clip space (y down, depth 0..1)
  vec4 eye;          // xyz: camera position
  vec4 ambientSum;   // rgb: Σ Ia over every light (the ambient term is ka·Σ Ia)
  uvec4 lightCounts; // ambient, directional, point, spot (shaders use specialization constants)
  GpuEnvironment environment;
  mat4 invViewProj; // clip -> world: the sky pass unprojects each pixel with it
  // Puts `lights` 256 bytes in: the shaders read them through a texel view (kBindingLightTexels),
  // whose offset must be a multiple of minTexelBufferOffsetAlignment, which is at most 256.
  vec4 reserved[2];
  GpuLight lights[kMaxLights]; // sorted by type: ambient, directional, point, spot
};

#endif
