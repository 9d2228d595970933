// The scene writer (scene_writer.h): every scene the project ships loads, writes and loads back to
// an equal scene, field by field (images' pixels and meshes' triangles too), and writing that
// again gives the same text; a scene with every field set does too; glTF models, loaded as a
// scene or placed by one, round-trip, and edits to their materials and lights are written as
// the format allows or refused with a message; saves never overwrite a file.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "io/gltf_scene.h"
#include "io/scene_loader.h"
#include "io/scene_writer.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path outputDir(const std::string &name) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "scene_writer" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readText(const fs::path &path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeText(const fs::path &path, const std::string &text) {
  std::ofstream(path, std::ios::binary) << text;
}

// ---- comparing scenes field by field ---------------------------------------------------------

// Collects the paths of the fields that differ.
struct Diff {
  std::vector<std::string> fields;
  template <class T> void check(const std::string &field, const T &a, const T &b) {
    if (!(a == b)) fields.push_back(field);
  }
};

std::string canonicalPath(const fs::path &p) {
  return fs::weakly_canonical(fs::absolute(p)).string();
}

// TextureImage::source with its file made canonical (the two scenes open it by other paths).
std::string canonicalSource(const std::string &source) {
  if (source.empty()) return source;
  Json j = Json::parse(source);
  if (j.contains("image")) j["image"] = canonicalPath(j["image"].get<std::string>());
  return j.dump();
}

void compareLights(Diff &d, const std::string &at, const Light &a, const Light &b) {
  d.check(at + ".type", a.type, b.type);
  d.check(at + ".name", a.name, b.name);
  d.check(at + ".position", a.position, b.position);
  d.check(at + ".direction", a.direction, b.direction);
  d.check(at + ".ambient", a.ambient, b.ambient);
  d.check(at + ".diffuse", a.diffuse, b.diffuse);
  d.check(at + ".specular", a.specular, b.specular);
  d.check(at + ".attenuation", a.attenuation, b.attenuation);
  d.check(at + ".cutoff", a.cutoffDegrees, b.cutoffDegrees);
  d.check(at + ".exponent", a.exponent, b.exponent);
  d.check(at + ".shadows.enabled", a.shadows.enabled, b.shadows.enabled);
  d.check(at + ".shadows.resolution", a.shadows.resolution, b.shadows.resolution);
  d.check(at + ".shadows.bias", a.shadows.bias, b.shadows.bias);
  d.check(at + ".shadows.slopeBias", a.shadows.slopeBias, b.shadows.slopeBias);
  d.check(at + ".shadows.normalOffset", a.shadows.normalOffset, b.shadows.normalOffset);
  d.check(at + ".shadows.pcf", a.shadows.pcf, b.shadows.pcf);
}

void compareObjects(Diff &d, const std::string &at, const Object &a, const Object &b) {
  d.check(at + ".name", a.name, b.name);
  const MeshDesc &m = a.mesh, &n = b.mesh;
  d.check(at + ".mesh.type", m.type, n.type);
  d.check(at + ".mesh.radius", m.radius, n.radius);
  d.check(at + ".mesh.tube", m.tube, n.tube);
  d.check(at + ".mesh.height", m.height, n.height);
  d.check(at + ".mesh.size", m.size, n.size);
  d.check(at + ".mesh.planeSize", m.planeSize, n.planeSize);
  d.check(at + ".mesh.planeSubdivisions", m.planeSubdivisions, n.planeSubdivisions);
  d.check(at + ".mesh.segments", m.segments, n.segments);
  d.check(at + ".mesh.rings", m.rings, n.rings);
  d.check(at + ".mesh.subdivisions", m.subdivisions, n.subdivisions);
  d.check(at + ".mesh.meshIndex", m.meshIndex, n.meshIndex);
  d.check(at + ".material", a.material, b.material);
  d.check(at + ".position", a.transform.position, b.transform.position);
  d.check(at + ".rotation", a.transform.rotationDegrees, b.transform.rotationDegrees);
  d.check(at + ".scale", a.transform.scale, b.transform.scale);
  d.check(at + ".parent", a.parent, b.parent);
  d.check(at + ".shading", a.shading, b.shading);
  d.check(at + ".model", a.model, b.model);
}

// Equal as scenes: everything but Scene::source and the image names (which name the files as
// each load opened them; the images' sources are compared with canonical paths).
::testing::AssertionResult sameScene(const Scene &a, const Scene &b) {
  Diff d;
  const Camera &c = a.camera, &e = b.camera;
  d.check("camera.position", c.position, e.position);
  d.check("camera.target", c.target, e.target);
  d.check("camera.up", c.up, e.up);
  d.check("camera.fov_y", c.fovYDegrees, e.fovYDegrees);
  d.check("camera.orthographic", c.orthographic, e.orthographic);
  d.check("camera.height", c.orthoHeight, e.orthoHeight);
  d.check("camera.near", c.nearPlane, e.nearPlane);
  d.check("camera.far", c.farPlane, e.farPlane);
  d.check("output.width", a.output.width, b.output.width);
  d.check("output.height", a.output.height, b.output.height);
  d.check("output.shading", a.output.shading, b.output.shading);
  d.check("output.background", a.output.background, b.output.background);
  d.check("output.samples", a.output.samples, b.output.samples);
  d.check("output.exposure", a.output.exposure, b.output.exposure);
  d.check("output.tonemap", std::string(toString(a.output.tonemap)),
          std::string(toString(b.output.tonemap)));
  const Environment &v = a.environment, &w = b.environment;
  d.check("environment.enabled", v.enabled, w.enabled);
  d.check("environment.type", v.type, w.type);
  d.check("environment.image", v.image, w.image);
  d.check("environment.intensity", v.intensity, w.intensity);
  d.check("environment.zenith", v.zenith, w.zenith);
  d.check("environment.horizon", v.horizon, w.horizon);
  d.check("environment.ground", v.ground, w.ground);
  d.check("lights.size", a.lights.size(), b.lights.size());
  for (std::size_t i = 0; i < std::min(a.lights.size(), b.lights.size()); ++i)
    compareLights(d, fmt::format("lights[{}]", i), a.lights[i], b.lights[i]);
  d.check("materials.size", a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < std::min(a.materials.size(), b.materials.size()); ++i)
    d.check(fmt::format("materials[{}] ('{}')", i, a.materials[i].name), a.materials[i],
            b.materials[i]);
  d.check("objects.size", a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < std::min(a.objects.size(), b.objects.size()); ++i)
    compareObjects(d, fmt::format("objects[{}]", i), a.objects[i], b.objects[i]);
  d.check("images.size", a.images.size(), b.images.size());
  for (std::size_t i = 0; i < std::min(a.images.size(), b.images.size()); ++i) {
    const TextureImage &x = a.images[i], &y = b.images[i];
    const std::string at = fmt::format("images[{}]", i);
    d.check(at + ".width", x.width, y.width);
    d.check(at + ".height", x.height, y.height);
    d.check(at + ".encoding", x.encoding, y.encoding);
    d.check(at + ".bytes", x.bytes, y.bytes);
    d.check(at + ".floats", x.floats, y.floats);
    d.check(at + ".source", canonicalSource(x.source), canonicalSource(y.source));
  }
  d.check("meshes.size", a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < std::min(a.meshes.size(), b.meshes.size()); ++i) {
    d.check(fmt::format("meshes[{}].vertices.size", i), a.meshes[i].vertices.size(),
            b.meshes[i].vertices.size());
    d.check(fmt::format("meshes[{}].indices", i), a.meshes[i].indices, b.meshes[i].indices);
  }
  d.check("models.size", a.models.size(), b.models.size());
  for (std::size_t i = 0; i < std::min(a.models.size(), b.models.size()); ++i) {
    const ModelPlacement &p = a.models[i], &q = b.models[i];
    const std::string at = fmt::format("models[{}]", i);
    d.check(at + ".file", canonicalPath(p.file), canonicalPath(q.file));
    d.check(at + ".name", p.name, q.name);
    d.check(at + ".material", p.material, q.material);
    d.check(at + ".shading", p.shading, q.shading);
    d.check(at + ".lightsImported", p.lightsImported, q.lightsImported);
    d.check(at + ".objectCount", p.objectCount, q.objectCount);
    d.check(at + ".imported", p.imported, q.imported);
    d.check(at + ".materials", p.materials, q.materials);
    d.check(at + ".lights.size", p.lights.size(), q.lights.size());
    for (std::size_t k = 0; k < std::min(p.lights.size(), q.lights.size()); ++k)
      compareLights(d, fmt::format("{}.lights[{}]", at, k), p.lights[k], q.lights[k]);
  }
  if (d.fields.empty()) return ::testing::AssertionSuccess();
  std::string list;
  for (const std::string &f : d.fields) list += (list.empty() ? "" : ", ") + f;
  return ::testing::AssertionFailure() << "fields differ: " << list;
}

// Writes `scene` to dir/name, loads it back, compares, and writes the reloaded scene again: the
// same text. Returns the text.
std::string expectRoundTrip(const Scene &scene, const fs::path &file) {
  Result<std::string> text = sceneToJson(scene, file);
  EXPECT_TRUE(text.ok()) << text.error().message;
  if (!text) return {};
  writeText(file, *text);
  Result<Scene> reloaded = loadSceneFile(file);
  EXPECT_TRUE(reloaded.ok()) << reloaded.error().message << "\n" << *text;
  if (!reloaded) return *text;
  EXPECT_TRUE(sameScene(scene, *reloaded)) << file << "\n" << *text;
  Result<std::string> again = sceneToJson(*reloaded, file);
  EXPECT_TRUE(again.ok()) << again.error().message;
  if (again) {
    EXPECT_EQ(*again, *text) << file;
  }
  return *text;
}

// ---- the project's scenes ----------------------------------------------------------------------

std::vector<fs::path> projectScenes() {
  std::vector<fs::path> scenes;
  const fs::path root(SHADELAB_SOURCE_DIR);
  for (const fs::path &dir : {root / "data/scenes", root / "data/scenes/gallery",
                              root / "data/scenes/showcase", root / "tests/hard"})
    for (const auto &entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".json") scenes.push_back(entry.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(SceneWriter, EveryProjectSceneRoundTrips) {
  const fs::path dir = outputDir("project");
  const std::vector<fs::path> scenes = projectScenes();
  ASSERT_GE(scenes.size(), 30u);
  for (const fs::path &path : scenes) {
    SCOPED_TRACE(path.string());
    Result<Scene> scene = loadSceneFile(path);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const std::string name =
        path.parent_path().filename().string() + "-" + path.filename().string();
    expectRoundTrip(*scene, dir / name);
  }
}

// ---- every field -------------------------------------------------------------------------------

// A 2 × 2 RGBA PNG at `path`.
void writeTinyPng(const fs::path &path) {
  const std::vector<std::uint8_t> rgba = {255, 0, 0,   255, 0,   255, 0,   255,
                                          0,   0, 255, 255, 255, 255, 255, 255};
  ASSERT_TRUE(writeImage8(path, 2, 2, rgba).ok());
}

// Every section with non-default values: an orthographic camera, each light type (with shadows),
// an image environment, materials with every field, textures from a file and each procedural
// pattern, mappings, each mesh type, inline and implicit default materials.
const char *kEveryField = R"({
  "camera": {"position": [1.5, 2, 3.25], "target": [0, 0.1, 0], "up": [0.1, 1, 0], "fov_y": 33.3,
             "near": 0.25, "far": 55, "orthographic": true, "height": 3.7},
  "output": {"width": 64, "height": 48, "shading": "gouraud", "background": [0.1, 0.2, 0.3],
             "samples": 4, "exposure": -1.25, "tonemap": "neutral"},
  "environment": {"type": "image", "image": "textures/sky.png", "colorspace": "linear",
                  "intensity": 1.7},
  "lights": [
    {"type": "ambient", "name": "fill", "ambient": [0.1, 0.1, 0.12]},
    {"type": "directional", "diffuse": [0.7, 0.7, 0.6], "specular": [1, 1, 1],
     "direction": [-0.3, -1, -0.2], "shadows": true},
    {"type": "point", "name": "bulb", "ambient": [0.01, 0, 0], "diffuse": [1, 0.5, 0.25],
     "position": [0, 3, 1], "attenuation": [1, 0.09, 0.032],
     "shadows": {"resolution": 256, "bias": 0.5, "slope_bias": 2, "pcf": 5, "normal_offset": 0.5}},
    {"type": "spot", "diffuse": [1, 1, 1], "specular": [0.3, 0.3, 0.3], "position": [2, 4, 2],
     "direction": [-1, -2, -1], "attenuation": [0.5, 0, 0.1], "cutoff": 27.5, "exponent": 8}
  ],
  "materials": {
    "shiny": {"ambient": [0.2, 0.1, 0.1], "diffuse": [0.6, 0.3, 0.3], "specular": [0.9, 0.9, 0.9],
              "shininess": 77.7, "specular_model": "blinn", "reflect": 0.3,
              "refract": {"amount": 0.4, "ior": 1.33}, "fresnel": true, "emissive": [0.01, 0.02, 0]},
    "photo": {"texture": {"image": "textures/wood.png", "colorspace": "srgb",
                          "wrap": ["mirror", "border"], "filter": "linear", "anisotropy": 4,
                          "border_color": "white", "scale": [2, -3], "offset": [0.25, 0.5],
                          "rotation": 33}},
    "checks": {"texture": {"checker": {"size": 4, "colors": [[1, 0.5, 0], [0, 0, 0.25]],
                                       "resolution": 64}, "wrap": "clamp", "filter": "nearest"},
               "mapping": {"proxy": "sphere", "method": "centroid", "center": [0, 0.5, 0],
                           "axis": [0.2, 1, 0.1], "radius": 1.5, "per_fragment": true}},
    "bricks": {"texture": {"brick": {"rows": 6, "columns": 3, "mortar": 0.05, "resolution": 128}},
               "mapping": {"proxy": "box", "method": "proxy_normal", "size": [1.5, 2.5]}},
    "grid": {"texture": {"uv_grid": {"cells": 4, "resolution": 64}, "rotation": -90},
             "mapping": {"proxy": "cylinder", "method": "object_normal", "axis": [1, 0, 0],
                         "radius": 0.5, "height": 3}}
  },
  "objects": [
    {"name": "ball", "mesh": {"type": "sphere", "radius": 0.75, "segments": 24, "rings": 12},
     "material": "shiny", "position": [-1, 0.5, 0], "rotation": [10, 20, 30],
     "scale": [1, -2, 0.5], "shading": "flat"},
    {"mesh": {"type": "icosphere", "radius": 0.5, "subdivisions": 2}, "material": "checks"},
    {"mesh": {"type": "plane", "size": [4, 3], "subdivisions": [4, 2]}, "material": "photo"},
    {"mesh": {"type": "cube", "size": 0.3}},
    {"mesh": {"type": "cylinder", "radius": 0.4, "height": 1.2, "segments": 16},
     "material": "grid", "shading": "phong"},
    {"mesh": {"type": "cone", "radius": 0.4, "height": 0.9, "segments": 12},
     "material": {"diffuse": [0.1, 0.9, 0.1], "shininess": 5}},
    {"mesh": {"type": "torus", "radius": 0.8, "tube": 0.1, "segments": 20, "rings": 8},
     "material": "bricks"},
    {"mesh": {"type": "cube"}}
  ]
})";

TEST(SceneWriter, EveryFieldRoundTrips) {
  const fs::path dir = outputDir("every_field");
  fs::create_directories(dir / "scenes/textures");
  writeTinyPng(dir / "scenes/textures/sky.png");
  writeTinyPng(dir / "scenes/textures/wood.png");
  writeText(dir / "scenes/every.json", kEveryField);
  Result<Scene> scene = loadSceneFile(dir / "scenes/every.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  // Into another folder: the image paths are rewritten relative to it.
  fs::create_directories(dir / "saved");
  const std::string text = expectRoundTrip(*scene, dir / "saved/every.json");
  EXPECT_NE(text.find("\"../scenes/textures/wood.png\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"shadows\": {"), std::string::npos) << text;
  EXPECT_EQ(scene->output.exposure, -1.25f);
  EXPECT_EQ(scene->output.tonemap, Tonemap::Neutral);
  // Numbers are written as the shortest decimal, arrays of numbers on one line.
  EXPECT_NE(text.find("\"fov_y\": 33.3,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"rotation\": 33"), std::string::npos) << text;
  EXPECT_NE(text.find("[1.5, 2, 3.25]"), std::string::npos) << text;
  // The inline material stays inline and the implicit default stays implicit.
  const Json j = Json::parse(text);
  EXPECT_TRUE(j["objects"][5]["material"].is_object()) << text;
  EXPECT_FALSE(j["objects"][7].contains("material")) << text;
  EXPECT_FALSE(j["materials"].contains("default")) << text;
}

TEST(SceneWriter, EditedValuesAreWrittenAndDirectionsStayUnit) {
  Result<Scene> scene = loadSceneFile(fs::path(SHADELAB_SOURCE_DIR) / "data/scenes/default.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const fs::path dir = outputDir("edited");
  // As the viewer edits: float maths on colours, positions and a renormalised direction.
  for (Light &l : scene->lights) {
    l.ambient *= 0.37f;
    if (l.type == LightType::Ambient) continue;
    l.diffuse *= 0.37f;
    if (l.type != LightType::Directional) l.position += glm::vec3(0.1f, -0.2f, 0.3f);
    if (l.type != LightType::Point)
      l.direction = normalizedDirection(l.direction + glm::vec3(0.013f, 0.0f, -0.07f));
  }
  for (Material &m : scene->materials) m.shininess = m.shininess * 1.1f + 0.01f;
  scene->camera.position = glm::vec3(0.123456789f, 1.987654321f, 3.3333333f);
  // As the panel's slider and combo leave them: any float within the range, any curve.
  scene->output.exposure = 0.7312345f;
  scene->output.tonemap = Tonemap::Aces;
  expectRoundTrip(*scene, dir / "edited.json");
}

TEST(SceneWriter, WhatAFileCannotSayIsAnError) {
  Scene scene;
  scene.objects.push_back(Object{.mesh = {.type = MeshType::Triangles}});
  scene.meshes.emplace_back();
  Result<std::string> r = sceneToJson(scene, "out/x.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("out/x.json: objects[0] has a triangle mesh", 0), 0u)
      << r.error().message;
  // A texture whose pixels were made in code has nothing to name.
  Scene textured;
  textured.images.push_back(TextureImage{.name = "made in code", .width = 1, .height = 1});
  textured.materials.push_back(Material{.name = "m", .texture = TextureRef{}});
  textured.objects.push_back(Object{.material = 0});
  r = sceneToJson(textured, "x.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("material \"m\": its image (made in code) has no file"),
            std::string::npos)
      << r.error().message;
}

// ---- glTF --------------------------------------------------------------------------------------

const char *kTinyPngDataUri =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAD0lEQVR4nGP4z8DA8J8BAAf/"
    "Af8Bf4mnAAAAAElFTkSuQmCC";

// dir/square.gltf: two unit squares (materials "red", and "tex" textured by `image`, a file name
// or a data URI) and a point light "bulb", its buffer in dir/square.bin.
fs::path writeSquareModel(const fs::path &dir, const std::string &image) {
  const std::vector<float> data = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, // positions
                                   0, 1, 1, 1, 1, 0, 0, 0};            // uvs
  std::ofstream(dir / "square.bin", std::ios::binary)
      .write(reinterpret_cast<const char *>(data.data()), std::streamsize(data.size() * 4));
  const Json primitive = {{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"mode", 6}};
  Json a = primitive, b = primitive;
  a["material"] = 0;
  b["material"] = 1;
  const Json doc = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", 80}, {"uri", "square.bin"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}}}},
      {"images", {{{"uri", image}}}},
      {"textures", {{{"source", 0}}}},
      {"materials",
       {{{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}},
        {{"name", "tex"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}}},
      {"meshes", {{{"name", "a"}, {"primitives", {a}}}, {{"name", "b"}, {"primitives", {b}}}}},
      {"nodes",
       {{{"mesh", 0}},
        {{"mesh", 1}, {"translation", {2, 0, 0}}},
        {{"translation", {0, 3, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}}},
      {"extensionsUsed", {"KHR_lights_punctual"}},
      {"extensions",
       {{"KHR_lights_punctual",
         {{"lights", {{{"type", "point"}, {"name", "bulb"}, {"intensity", 5}}}}}}}},
      {"scenes", {{{"nodes", {0, 1, 2}}}}},
      {"scene", 0}};
  writeText(dir / "square.gltf", doc.dump(2));
  return dir / "square.gltf";
}

TEST(SceneWriter, GltfModelLoadedAsASceneRoundTrips) {
  const fs::path dir = outputDir("gltf_model");
  fs::create_directories(dir / "models");
  writeTinyPng(dir / "models/tex.png");
  const fs::path model = writeSquareModel(dir / "models", "tex.png");
  Result<Scene> scene = loadSceneOrModel(model);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const std::string text = expectRoundTrip(*scene, dir / "square-edited.json");
  const Json j = Json::parse(text);
  ASSERT_EQ(j["objects"].size(), 1u) << text;
  EXPECT_EQ(j["objects"][0]["mesh"]["path"], "models/square.gltf") << text;
  EXPECT_TRUE(j["lights"].empty()) << "the model's own light is imported again\n" << text;
  EXPECT_TRUE(j["materials"].empty()) << text;
}

TEST(SceneWriter, GltfPlacementsRoundTripAndEditsAreOverrides) {
  const fs::path dir = outputDir("gltf_scene");
  writeTinyPng(dir / "tex.png");
  writeSquareModel(dir, "tex.png");
  writeText(dir / "scene.json", R"({
    "lights": [{"type": "ambient", "ambient": [0.2, 0.2, 0.2]}],
    "materials": {"red": {"diffuse": [0.9, 0.1, 0.1]}, "blue": {"diffuse": [0, 0, 1]}},
    "objects": [
      {"mesh": {"type": "sphere"}},
      {"name": "left", "mesh": {"type": "gltf", "path": "square.gltf"}, "position": [-2, 0, 0],
       "rotation": [0, 45, 0], "shading": "flat"},
      {"name": "right", "mesh": {"type": "gltf", "path": "square.gltf", "lights": false},
       "material": "blue", "scale": [2, 2, 2]},
      {"mesh": {"type": "gltf", "path": "square.gltf"}, "material": {"diffuse": [0.5, 0.5, 0]}}
    ]
  })");
  Result<Scene> scene = loadSceneFile(dir / "scene.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->models.size(), 3u);
  expectRoundTrip(*scene, dir / "copy.json");

  // An imported material edited: written as a material of its name, replacing the imported one.
  Scene edited = *scene;
  const std::uint32_t tex = *edited.models[0].materials[1];
  ASSERT_EQ(edited.materials[tex].name, "tex");
  edited.materials[tex].diffuse = glm::vec3(0.25f);
  edited.materials[tex].texture->filter = TextureFilter::Nearest;
  // And an imported light: every light is written, the placements leave theirs out.
  edited.lights.back().diffuse = glm::vec3(0.5f);
  Result<std::string> text = sceneToJson(edited, dir / "edited.json");
  ASSERT_TRUE(text.ok()) << text.error().message;
  const Json j = Json::parse(*text);
  ASSERT_TRUE(j["materials"].contains("tex")) << *text;
  EXPECT_EQ(j["materials"]["tex"]["texture"]["image"], "tex.png") << *text;
  EXPECT_EQ(j["lights"].size(), edited.lights.size()) << *text;
  EXPECT_EQ(j["objects"][1]["mesh"]["lights"], false) << *text;
  ASSERT_TRUE(saveScene(edited, dir / "edited.json").ok());
  Result<Scene> reloaded = loadSceneFile(dir / "edited.json");
  ASSERT_TRUE(reloaded.ok()) << reloaded.error().message;
  ASSERT_EQ(reloaded->objects.size(), edited.objects.size());
  for (std::size_t i = 0; i < edited.objects.size(); ++i)
    EXPECT_EQ(reloaded->materials[reloaded->objects[i].material],
              edited.materials[edited.objects[i].material])
        << "objects[" << i << "] " << edited.objects[i].name;
  ASSERT_EQ(reloaded->lights.size(), edited.lights.size());
  EXPECT_EQ(reloaded->lights.back().diffuse, glm::vec3(0.5f));
  // Written again, the edited scene is a fixed point.
  expectRoundTrip(*reloaded, dir / "edited-again.json");

  // One object of a placement moved on its own: a scene file cannot say that.
  Scene moved = *scene;
  moved.objects[1].transform.position.y += 1.0f;
  Result<std::string> bad = sceneToJson(moved, dir / "moved.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("has another transform than the rest of"), std::string::npos)
      << bad.error().message;
}

TEST(SceneWriter, EditedMaterialWithAnEmbeddedTextureIsRefused) {
  const fs::path dir = outputDir("gltf_embedded");
  const fs::path model = writeSquareModel(dir, kTinyPngDataUri);
  Result<Scene> scene = loadSceneOrModel(model);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  expectRoundTrip(*scene, dir / "as-is.json"); // unedited: the model brings its image again
  const std::uint32_t tex = *scene->models[0].materials[1];
  scene->materials[tex].shininess += 1.0f;
  Result<std::string> r = sceneToJson(*scene, dir / "edited.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("embedded in a glTF file"), std::string::npos)
      << r.error().message;
  // Untextured imported materials can still be edited.
  scene->materials[tex].shininess -= 1.0f;
  scene->materials[*scene->models[0].materials[0]].diffuse = glm::vec3(0.5f);
  EXPECT_TRUE(sceneToJson(*scene, dir / "edited.json").ok());
}

TEST(SceneWriter, SharedGltfModelsRoundTrip) {
  const fs::path data = fs::path(SHADELAB_TEST_DATA_DIR) / "gltf";
  if (!fs::is_directory(data)) FAIL() << "missing test data (tests/data): " << data;
  const fs::path dir = outputDir("gltf_shared");
  for (const char *file : {"assimp/BoxTextured-glTF/BoxTextured.gltf",
                           "assimp/BoxTextured-glTF-Binary/BoxTextured.glb",
                           "assimp/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(fs::exists(data / file)) << "missing test data (tests/data): " << file;
    Result<Scene> scene = loadSceneOrModel(data / file);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    expectRoundTrip(*scene, dir / (fs::path(file).stem().string() + ".json"));
  }
}

// ---- saving ------------------------------------------------------------------------------------

TEST(SceneWriter, SavesBesideTheOriginalWithoutOverwriting) {
  const fs::path dir = outputDir("save");
  const std::string original = readText(fs::path(SHADELAB_SOURCE_DIR) / "data/scenes/default.json");
  writeText(dir / "default.json", original);
  Result<Scene> scene = loadSceneFile(dir / "default.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  Result<fs::path> first = saveEditedScene(*scene);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(*first, dir / "default-edited.json");
  Result<fs::path> second = saveEditedScene(*scene);
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_EQ(*second, dir / "default-edited-2.json");
  EXPECT_EQ(readText(*first), readText(*second));
  EXPECT_EQ(readText(dir / "default.json"), original);
  // An existing file is never replaced.
  Result<void> again = saveScene(*scene, *first);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("exists"), std::string::npos) << again.error().message;
  for (const auto &entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "a temporary file was left: " << entry.path();
}

} // namespace
} // namespace sl
