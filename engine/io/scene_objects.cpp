#include "io/scene_objects.h"

#include <cmath>
#include <utility>

#include "core/log.h"
#include "core/text.h"
#include "io/gltf_import.h"
#include "io/gltf_scene.h"
#include "io/scene_loader.h"
#include "io/scene_materials.h"

namespace sl {

namespace {

constexpr std::array kMeshTypes = {MeshType::Sphere, MeshType::Icosphere, MeshType::Plane,
                                   MeshType::Cube,   MeshType::Cylinder,  MeshType::Cone,
                                   MeshType::Torus};

constexpr std::string_view kObjectFields[] = {"name",     "mesh",  "material", "position",
                                              "rotation", "scale", "shading"};
constexpr std::string_view kGltfMeshFields[] = {"type", "path", "lights"};
// Meshes: each type reads its own subset of these.
constexpr std::string_view kMeshFields[] = {"type", "radius",   "tube",  "height",
                                            "size", "segments", "rings", "subdivisions"};
constexpr std::string_view kSphereFields[] = {"type", "radius", "segments", "rings"};
constexpr std::string_view kIcosphereFields[] = {"type", "radius", "subdivisions"};
constexpr std::string_view kPlaneFields[] = {"type", "size", "subdivisions"};
constexpr std::string_view kCubeFields[] = {"type", "size"};
constexpr std::string_view kCylinderFields[] = {"type", "radius", "height", "segments"};
constexpr std::string_view kTorusFields[] = {"type", "radius", "tube", "segments", "rings"};

// Triangles the generator makes (an upper bound where poles or caps make fewer).
std::uint64_t triangleCount(const MeshDesc &m) {
  using U = std::uint64_t;
  switch (m.type) {
  case MeshType::Sphere:
    return 2 * U(m.segments) * m.rings;
  case MeshType::Icosphere:
    return 20 * (U(1) << (2 * m.subdivisions));
  case MeshType::Plane:
    return 2 * U(m.planeSubdivisions.x) * m.planeSubdivisions.y;
  case MeshType::Cube:
    return 12;
  case MeshType::Cylinder:
    return 4 * U(m.segments);
  case MeshType::Cone:
    return 2 * U(m.segments);
  case MeshType::Torus:
    return 2 * U(m.segments) * m.rings;
  case MeshType::Triangles: // file meshes: the importer enforces the limit
    return 0;
  }
  return 0;
}

// Each type's fields; Triangles is not a type a scene file names ("gltf" is read separately).
constexpr std::pair<MeshType, FieldNames> kMeshTypeFields[] = {
    {MeshType::Sphere, kSphereFields},     {MeshType::Icosphere, kIcosphereFields},
    {MeshType::Plane, kPlaneFields},       {MeshType::Cube, kCubeFields},
    {MeshType::Cylinder, kCylinderFields}, {MeshType::Cone, kCylinderFields},
    {MeshType::Torus, kTorusFields}};

FieldNames meshFields(MeshType type) {
  for (const auto &[t, fields] : kMeshTypeFields)
    if (t == type) return fields;
  return {};
}

// The plane's size and subdivisions are pairs (x, z); the other meshes' are numbers.
void readSizeAndSubdivisions(const JsonNode &n, MeshDesc &mesh) {
  if (mesh.type == MeshType::Plane) {
    if (const JsonNode f = member(n, "size")) {
      const auto s = readArray<2>(f, "numbers (x, z)", readPositive);
      mesh.planeSize = {s[0], s[1]};
    }
    if (const JsonNode f = member(n, "subdivisions")) {
      const auto s = readArray<2>(f, "integers (x, z)", [](const JsonNode &c) {
        return readIntegerIn(c, 1, kMaxTessellation);
      });
      mesh.planeSubdivisions = {s[0], s[1]};
    }
  } else {
    if (const JsonNode f = member(n, "size")) mesh.size = readPositive(f);
    if (const JsonNode f = member(n, "subdivisions"))
      mesh.subdivisions = readIntegerIn(f, 0, kMaxIcosphereSubdivisions);
  }
}

MeshDesc readMesh(const JsonNode &n) {
  expectObject(n);
  const JsonNode typeNode = member(n, "type");
  if (!typeNode)
    failAt(typeNode, "missing; every mesh needs a type (sphere, icosphere, plane, cube, cylinder, "
                     "cone, torus, or gltf with a path)");
  MeshDesc mesh;
  mesh.type = readEnum(typeNode, kMeshTypes, "mesh type");
  checkFields(n, meshFields(mesh.type),
              {.otherVariants = kMeshFields,
               .variant = withArticle(fmt::format("{} mesh", toString(mesh.type)))});

  const std::uint32_t minRings = mesh.type == MeshType::Torus ? 3 : 2;
  if (const JsonNode f = member(n, "radius")) mesh.radius = readPositive(f);
  if (const JsonNode f = member(n, "tube")) mesh.tube = readPositive(f);
  if (const JsonNode f = member(n, "height")) mesh.height = readPositive(f);
  if (const JsonNode f = member(n, "segments"))
    mesh.segments = readIntegerIn(f, 3, kMaxTessellation);
  if (const JsonNode f = member(n, "rings"))
    mesh.rings = readIntegerIn(f, minRings, kMaxTessellation);
  readSizeAndSubdivisions(n, mesh);

  const std::uint64_t triangles = triangleCount(mesh);
  if (triangles > kMaxTrianglesPerObject)
    failAt(n, fmt::format("would have {} triangles; at most {} per object are supported", triangles,
                          kMaxTrianglesPerObject));
  return mesh;
}

glm::vec3 readScale(const JsonNode &n) {
  const auto s = readArray<3>(n, "numbers", [](const JsonNode &c) {
    const double v = readFloatValue(c);
    if (v == 0.0) failAt(c, "must be non-zero (a zero scale has no inverse)");
    if (!(std::fabs(v) >= kMinScaleMagnitude && std::fabs(v) <= kMaxScaleMagnitude))
      failAt(c, fmt::format("magnitude must be in [{:g}, {:g}], got {}", kMinScaleMagnitude,
                            kMaxScaleMagnitude, v));
    return float(v);
  });
  return {s[0], s[1], s[2]};
}

// Resolves "material": a name, an inline material, or (absent) the material named "default", which
// is created when the file defines none.
std::uint32_t readObjectMaterial(const JsonNode &object, std::vector<Material> &materials,
                                 MaterialIndex &index, SceneLoading &in) {
  const JsonNode f = member(object, "material");
  if (!f) {
    auto [it, added] = index.emplace("default", std::uint32_t(materials.size()));
    if (added) materials.push_back(Material{.name = "default"});
    return it->second;
  }
  if (f->is_string()) {
    const std::string name = readString(f);
    auto it = index.find(name);
    if (it == index.end()) {
      std::vector<std::string_view> names;
      for (const auto &[n, i] : index) names.push_back(n);
      failAt(f, fmt::format("unknown material '{}'{}", name, spellingHint(name, names)));
    }
    return it->second;
  }
  if (!f->is_object())
    failAt(f, "must be a material name or a material object, got " + describeJson(*f));
  materials.push_back(readMaterial(f, f.path, in));
  return std::uint32_t(materials.size() - 1);
}

Transform readTransform(const JsonNode &n) {
  Transform t;
  if (const JsonNode f = member(n, "position")) t.position = readVec3(f);
  if (const JsonNode f = member(n, "rotation")) t.rotationDegrees = readVec3(f);
  if (const JsonNode f = member(n, "scale")) t.scale = readScale(f);
  return t;
}

// An object whose mesh is a glTF file becomes one object per imported primitive, placed by the
// object's transform on top of the file's node hierarchy. Imported materials are used unless the
// scene defines a material of the same name (which overrides them) or the object names one.
void readGltfObject(const JsonNode &n, const JsonNode &mesh, SceneLoading &in,
                    MaterialIndex &index) {
  checkFields(mesh, kGltfMeshFields);
  const JsonNode pathNode = member(mesh, "path");
  if (!pathNode) failAt(pathNode, "missing; a gltf mesh needs the file's path");
  const std::filesystem::path file = readFilePath(pathNode, in.dir);
  Result<GltfModel> model = importGltf(file, in.options);
  if (!model) failAt(pathNode, model.error().message);
  for (const std::string &w : model->warnings) log::warnOnce(file.string() + ": " + w);
  Scene &scene = *in.scene;
  ModelPlacement placement{.file = file};
  if (const JsonNode f = member(mesh, "lights")) placement.lightsImported = readBool(f);
  if (const JsonNode f = member(n, "name")) placement.name = readString(f);
  if (member(n, "material")) placement.material = readObjectMaterial(n, scene.materials, index, in);
  if (const JsonNode f = member(n, "shading"))
    placement.shading = readEnum(f, kShadingMethods, "shading method");
  const Transform transform = readTransform(n);
  appendModel(scene, std::move(model->scene), std::move(placement), transform,
              [&](const std::string &materialName) -> std::optional<std::uint32_t> {
                auto it = index.find(materialName);
                if (it == index.end()) return std::nullopt;
                return it->second;
              });
}

} // namespace

void readObject(const JsonNode &n, SceneLoading &in, MaterialIndex &index) {
  checkFields(n, kObjectFields);
  const JsonNode mesh = member(n, "mesh");
  if (!mesh) failAt(mesh, "missing; every object needs a mesh");
  if (mesh->is_object()) {
    const JsonNode type = member(mesh, "type");
    if (type && type->is_string() && type->get<std::string>() == "gltf")
      return readGltfObject(n, mesh, in, index);
  }
  Object object;
  if (const JsonNode f = member(n, "name")) object.name = readString(f);
  object.mesh = readMesh(mesh);
  object.material = readObjectMaterial(n, in.scene->materials, index, in);
  object.transform = readTransform(n);
  if (const JsonNode f = member(n, "shading"))
    object.shading = readEnum(f, kShadingMethods, "shading method");
  in.scene->objects.push_back(std::move(object));
}

} // namespace sl
