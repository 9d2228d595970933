#pragma once
// The values the sections of a scene file share (docs/scene-format.md): numbers stored as 32-bit
// floats, colours, directions, colour spaces, file names and image files; the enums the format
// names; and what reading needs beyond the JSON. Internal to the scene loader: scene_loader.cpp
// reads the file's top level, scene_{lights,materials,objects,environment}.cpp its sections.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "io/json_reader.h"
#include "io/load_options.h"
#include "scene/scene.h"
#include "texture/texture_image.h"

namespace sl {

// Where relative paths start, and the scene that images and imported meshes are added to.
struct SceneLoading {
  std::filesystem::path dir;
  Scene *scene;
  LoadOptions options; // passed on to every glTF model the scene places
};

// Named materials and where they are in Scene::materials.
using MaterialIndex = std::map<std::string, std::uint32_t, std::less<>>;

// A number stored as a float: it must stay finite when narrowed.
double readFloatValue(const JsonNode &n);
float readFloat(const JsonNode &n);
float readFloatAtLeast(const JsonNode &n, double min);
float readPositive(const JsonNode &n); // > 0, and not 0 as a float

glm::vec3 readVec3(const JsonNode &n);
// Linear RGB, each channel ≥ 0 (no upper bound: intensities and coefficients may exceed 1).
glm::vec3 readColor(const JsonNode &n);
// Normalised in double precision (normalizedDirection); a zero vector has no direction.
glm::vec3 readDirection(const JsonNode &n);

// "colorspace": true for "srgb" (colour, decoded to linear), false for "linear" (data).
bool readColorspace(const JsonNode &n);

// A file name, relative to the scene file's folder `dir` unless absolute: a non-empty string.
std::filesystem::path readFilePath(const JsonNode &n, const std::filesystem::path &dir);
// The image file `n` names, decoded; its problems are reported at `n`.
TextureImage readImageFile(const JsonNode &n, const std::filesystem::path &dir, bool colour);

// "a point light", "an icosphere mesh".
std::string withArticle(std::string_view noun);

inline constexpr std::array kShadingMethods = {ShadingMethod::Flat, ShadingMethod::Gouraud,
                                               ShadingMethod::Phong};
// output.exposure (and a batch job's "exposure"): stops in [-kMaxExposureStops, kMaxExposureStops].
float readExposure(const JsonNode &n);
// output.tonemap (and a batch job's "tonemap"): one of kAllTonemaps by name; a misspelt one gets
// the nearest name as a hint ("acse": did you mean 'aces'?).
Tonemap readTonemap(const JsonNode &n);

} // namespace sl
