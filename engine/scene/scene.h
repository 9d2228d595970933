#pragma once
// The scene model: what a scene file (docs/scene-format.md) describes, after validation. Plain
// data; the loader (scene_loader.h) guarantees every value is finite and in range, so renderers
// need not check again. Units: angles in degrees, distances in scene units, colours linear RGB.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "shading/shared_types.h"

namespace sl {

// Where the reflection model is evaluated: per triangle, per vertex, or per pixel.
enum class ShadingMethod : std::uint32_t { Flat, Gouraud, Phong };
inline constexpr ShadingMethod kAllShadingMethods[] = {ShadingMethod::Flat, ShadingMethod::Gouraud,
                                                       ShadingMethod::Phong};
std::optional<ShadingMethod>
parseShadingMethod(std::string_view name); // "flat", "gouraud", "phong"
const char *toString(ShadingMethod method);

enum class LightType : std::uint32_t {
  Ambient = gpu::kLightAmbient,
  Directional = gpu::kLightDirectional,
  Point = gpu::kLightPoint,
  Spot = gpu::kLightSpot,
};
const char *toString(LightType type);

struct Light {
  LightType type = LightType::Point;
  std::string name;                        // optional, for messages and the viewer
  glm::vec3 position{0.0f};                // point, spot
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // unit; the way the light travels (l = −direction)
  glm::vec3 ambient{0.0f};                 // Ia
  glm::vec3 diffuse{0.0f};                 // Id
  glm::vec3 specular{0.0f};                // Is
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f}; // a, b, c of 1/(a + b·d + c·d²); a,b,c ≥ 0, sum > 0
  float cutoffDegrees = 45.0f;             // spot: half-angle of the cone, in [0, 180]
  float exponent = 0.0f;                   // spot: cos^e falloff inside the cone, ≥ 0
};

enum class SpecularModel : std::uint32_t {
  Phong = gpu::kSpecularPhong,
  Blinn = gpu::kSpecularBlinn
};

struct Material {
  std::string name;
  glm::vec3 ambient{0.1f};  // ka
  glm::vec3 diffuse{0.8f};  // kd
  glm::vec3 specular{0.0f}; // ks
  float shininess = 32.0f;  // α ≥ 0
  SpecularModel specularModel = SpecularModel::Phong;
  // Environment effects (shaders/include/shadelab/environment.h), used only when the scene has an
  // environment: the mirror reflection's weight, the refraction's weight and index of refraction,
  // and Schlick Fresnel on the reflection.
  float reflect = 0.0f;       // [0, 1]
  float refractAmount = 0.0f; // [0, 1]
  float ior = 1.5f;           // > 0 (< 1: a less dense medium, with total internal reflection)
  bool fresnel = false;
  bool hasEffects() const { return reflect > 0.0f || refractAmount > 0.0f; }
};

// The procedural sky: drawn as the background, and what reflective and refractive materials see.
struct Environment {
  bool enabled = false;
  glm::vec3 zenith{0.25f, 0.45f, 0.85f};
  glm::vec3 horizon{0.8f, 0.85f, 0.9f};
  glm::vec3 ground{0.3f, 0.27f, 0.22f};
};

enum class MeshType { Sphere, Icosphere, Plane, Cube, Cylinder, Cone, Torus };
const char *toString(MeshType type);

// Parameters of a procedural mesh; each type reads only its own fields (primitives.h).
struct MeshDesc {
  MeshType type = MeshType::Sphere;
  float radius = 1.0f;                  // sphere, icosphere, cylinder, cone, torus (ring radius)
  float tube = 0.25f;                   // torus: tube radius
  float height = 2.0f;                  // cylinder, cone: along y, centred on the origin
  float size = 1.0f;                    // cube: edge length
  glm::vec2 planeSize{2.0f, 2.0f};      // plane: extent in x and z
  glm::uvec2 planeSubdivisions{1u, 1u}; // plane: quads along x and z, ≥ 1
  std::uint32_t segments = 32;          // around the axis (sphere, cylinder, cone, torus), ≥ 3
  std::uint32_t rings = 16;       // sphere: latitude bands ≥ 2; torus: around the tube ≥ 3
  std::uint32_t subdivisions = 3; // icosphere: subdivision level, 0..8
};

// Scale, then rotation (degrees about x, then y, then z: R = Rz·Ry·Rx), then translation.
struct Transform {
  glm::vec3 position{0.0f};
  glm::vec3 rotationDegrees{0.0f};
  glm::vec3 scale{1.0f}; // every component non-zero; negative mirrors (winding flips)
};

struct Object {
  std::string name;
  MeshDesc mesh;
  std::uint32_t material = 0; // index into Scene::materials
  Transform transform;
  std::optional<ShadingMethod> shading; // overrides Output::shading
};

struct Camera {
  glm::vec3 position{0.0f, 1.0f, 4.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovYDegrees = 45.0f; // vertical field of view, in (0, 180)
  float nearPlane = 0.1f;    // 0 < near < far
  float farPlane = 100.0f;
};

struct Output {
  std::uint32_t width = 800;
  std::uint32_t height = 600;
  ShadingMethod shading = ShadingMethod::Phong;
  glm::vec3 background{0.0f}; // linear RGB of pixels no object covers
  std::uint32_t samples = 1;  // MSAA samples per pixel: a power of two the device supports
};

struct Scene {
  std::filesystem::path source; // the file it was loaded from (empty when built in code)
  Camera camera;
  Output output;
  Environment environment;
  std::vector<Light> lights;
  std::vector<Material> materials;
  std::vector<Object> objects;
};

// The method an object is drawn with: a command-line override, else the object's own, else the
// scene output's.
ShadingMethod effectiveShading(const Scene &scene, const Object &object,
                               std::optional<ShadingMethod> override);

} // namespace sl
