#include "io/scene_environment.h"

#include "texture/cube_faces.h"

namespace sl {

namespace {

constexpr std::string_view kEnvironmentFields[] = {"type",  "zenith", "horizon",   "ground",
                                                   "image", "faces",  "intensity", "colorspace"};
constexpr std::string_view kSkyFields[] = {"type", "zenith", "horizon", "ground"};
constexpr std::string_view kImageEnvironmentFields[] = {"type", "image", "intensity", "colorspace"};
constexpr std::string_view kCubeEnvironmentFields[] = {"type", "faces", "intensity", "colorspace"};

// A cube environment's six face files (cube_faces.h), resampled into the equirectangular image
// every image environment uses, so that the GPU and the CPU reference sample one kind of image.
// The image's source records the faces, for the scene writer.
TextureImage readCubeFaces(const JsonNode &env, const std::filesystem::path &dir, bool colour) {
  const JsonNode faces = member(env, "faces");
  if (!faces) failAt(faces, "missing; an object naming the six face files px, nx, py, ny, pz, nz");
  checkFields(faces, kCubeFaceNames);
  std::array<TextureImage, 6> images;
  std::array<std::filesystem::path, 6> paths;
  std::array<std::string, 6> facePaths;
  for (std::size_t k = 0; k < kCubeFaceNames.size(); ++k) {
    const JsonNode file = member(faces, kCubeFaceNames[k]);
    facePaths[k] = file.path;
    if (!file) failAt(file, "missing; the cube needs all six faces px, nx, py, ny, pz, nz");
    paths[k] = readFilePath(file, dir);
    Result<TextureImage> loaded = loadTextureImage(paths[k], colour);
    if (!loaded) failAt(file, loaded.error().message);
    images[k] = std::move(*loaded);
  }
  if (auto problem = checkCubeFaces(images))
    failAt(facePaths[std::size_t(problem->face)], problem->message);
  Result<TextureImage> equirect = cubeFacesToEquirect(images);
  if (!equirect) failAt(faces, equirect.error().message);
  equirect->source = cubeFacesSource(paths, colour);
  return std::move(*equirect);
}

// "sky", "image" or "cube"; then the fields that type has.
std::string readEnvironmentType(const JsonNode &n) {
  const JsonNode type = member(n, "type");
  if (!type)
    failAt(type, "missing; \"sky\" (the procedural sky), \"image\" (an equirectangular image) or "
                 "\"cube\" (six cube faces)");
  const std::string kind = type->is_string() ? type->get<std::string>() : "";
  if (kind != "sky" && kind != "image" && kind != "cube")
    failAt(type, "must be \"sky\", \"image\" or \"cube\", got " + describeJson(*type));
  if (kind == "cube")
    checkFields(n, kCubeEnvironmentFields,
                {.otherVariants = kEnvironmentFields, .variant = "a cube environment"});
  else if (kind == "image")
    checkFields(n, kImageEnvironmentFields,
                {.otherVariants = kEnvironmentFields, .variant = "an image environment"});
  else
    checkFields(n, kSkyFields, {.otherVariants = kEnvironmentFields, .variant = "the sky"});
  return kind;
}

} // namespace

Environment readEnvironment(const JsonNode &n, SceneLoading &in) {
  expectObject(n);
  const std::string kind = readEnvironmentType(n);
  Environment env;
  env.enabled = true;
  if (const JsonNode c = member(n, "zenith")) env.zenith = readColor(c);
  if (const JsonNode c = member(n, "horizon")) env.horizon = readColor(c);
  if (const JsonNode c = member(n, "ground")) env.ground = readColor(c);
  if (kind == "sky") return env;
  env.type = EnvironmentType::Image;
  bool colour = true;
  if (const JsonNode cs = member(n, "colorspace")) colour = readColorspace(cs);
  TextureImage pixels;
  if (kind == "cube") {
    pixels = readCubeFaces(n, in.dir, colour);
  } else {
    const JsonNode file = member(n, "image");
    if (!file) failAt(file, "missing; the equirectangular image's file");
    pixels = readImageFile(file, in.dir, colour);
  }
  env.image = std::uint32_t(in.scene->images.size());
  in.scene->images.push_back(std::move(pixels));
  if (const JsonNode i = member(n, "intensity")) env.intensity = readFloatAtLeast(i, 0.0);
  return env;
}

} // namespace sl
