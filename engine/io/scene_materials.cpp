#include "io/scene_materials.h"

#include <cmath>

#include "texture/procedural.h"

namespace sl {

namespace {

constexpr std::string_view kMaterialFields[] = {
    "ambient", "diffuse", "specular", "shininess", "specular_model", "reflect",
    "refract", "fresnel", "emissive", "texture",   "mapping"};
constexpr std::string_view kRefractFields[] = {"amount", "ior"};
constexpr std::string_view kTextureFields[] = {"image",      "checker", "brick",    "uv_grid",
                                               "colorspace", "wrap",    "filter",   "anisotropy",
                                               "scale",      "offset",  "rotation", "border_color"};
constexpr std::string_view kCheckerFields[] = {"size", "colors", "resolution"};
constexpr std::string_view kBrickFields[] = {"rows", "columns", "colors", "mortar", "resolution"};
constexpr std::string_view kUvGridFields[] = {"cells", "resolution"};
constexpr std::string_view kMappingFields[] = {"proxy",  "method", "center", "axis",
                                               "radius", "height", "size",   "per_fragment"};

constexpr std::array kSpecularModels = {SpecularModel::Phong, SpecularModel::Blinn};
constexpr std::array kWrapModes = {WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp,
                                   WrapMode::Border};
constexpr std::array kTextureFilters = {TextureFilter::Nearest, TextureFilter::Linear,
                                        TextureFilter::Trilinear};
constexpr std::array kBorderColors = {BorderColor::TransparentBlack, BorderColor::OpaqueBlack,
                                      BorderColor::OpaqueWhite};
constexpr std::array kProxies = {MappingProxy::Plane, MappingProxy::Cylinder, MappingProxy::Sphere,
                                 MappingProxy::Box};
constexpr std::array kMethods = {MappingMethod::ProxyNormal, MappingMethod::ObjectNormal,
                                 MappingMethod::Centroid};

const char *specularModelName(SpecularModel model) {
  return model == SpecularModel::Blinn ? "blinn" : "phong";
}

// Procedural images: small integers, so that a typo cannot ask for a gigabyte.
std::uint32_t readResolution(const JsonNode &n) { return readIntegerIn(n, 1, 4096); }

std::array<glm::vec3, 2> readTwoColors(const JsonNode &n) {
  const auto c = readArray<2>(n, "colours", readColor);
  return {c[0], c[1]};
}

Result<TextureImage> readChecker(const JsonNode &n) {
  checkFields(n, kCheckerFields);
  std::uint32_t squares = 8, resolution = 256;
  glm::vec3 a(1.0f), b(0.0f);
  if (const JsonNode f = member(n, "size")) squares = readIntegerIn(f, 1, 1024);
  if (const JsonNode f = member(n, "colors")) {
    const auto c = readTwoColors(f);
    a = c[0], b = c[1];
  }
  if (const JsonNode f = member(n, "resolution")) resolution = readResolution(f);
  return makeChecker(squares, a, b, resolution);
}

Result<TextureImage> readBrick(const JsonNode &n) {
  checkFields(n, kBrickFields);
  BrickDesc d;
  if (const JsonNode f = member(n, "rows")) d.rows = readIntegerIn(f, 1, 256);
  if (const JsonNode f = member(n, "columns")) d.columns = readIntegerIn(f, 1, 256);
  if (const JsonNode f = member(n, "colors")) {
    const auto c = readTwoColors(f);
    d.brick = c[0], d.mortar = c[1];
  }
  if (const JsonNode f = member(n, "mortar")) {
    d.mortarWidth = readPositive(f);
    if (!(d.mortarWidth < 0.5f)) failAt(f, "must be < 0.5 (a fraction of the texture side)");
  }
  if (const JsonNode f = member(n, "resolution")) d.resolution = readResolution(f);
  return makeBrick(d);
}

Result<TextureImage> readUvGrid(const JsonNode &n) {
  checkFields(n, kUvGridFields);
  std::uint32_t cells = 8, resolution = 512;
  if (const JsonNode f = member(n, "cells")) cells = readIntegerIn(f, 1, 256);
  if (const JsonNode f = member(n, "resolution")) resolution = readResolution(f);
  return makeUvGrid(cells, resolution);
}

// A procedural pattern; its source records the fields, for the scene writer.
TextureImage readProcedural(const JsonNode &n, std::string_view kind) {
  expectObject(n);
  Result<TextureImage> image = kind == "checker" ? readChecker(n)
                               : kind == "brick" ? readBrick(n)
                                                 : readUvGrid(n);
  if (!image) failAt(n, image.error().message);
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  fields[std::string(kind)] = *n;
  image->source = fields.dump();
  return std::move(*image);
}

// The texture's one source: "image", "checker", "brick" or "uv_grid".
std::string_view textureSource(const JsonNode &n) {
  const char *source = nullptr;
  for (const char *s : {"image", "checker", "brick", "uv_grid"})
    if (const JsonNode f = member(n, s)) {
      if (source) failAt(f, fmt::format("a texture has one source; it already has \"{}\"", source));
      source = s;
    }
  if (!source) failAt(n, "needs a source: \"image\", \"checker\", \"brick\" or \"uv_grid\"");
  return source;
}

// How the texture is sampled and placed: wrap, filter, anisotropy, uv transform, border.
void readSampling(const JsonNode &n, TextureRef &t) {
  if (const JsonNode f = member(n, "wrap")) {
    auto wrap = [](const JsonNode &c) { return readEnum(c, kWrapModes, "wrap mode"); };
    if (f->is_string()) {
      const WrapMode w = wrap(f);
      t.wrap = {w, w};
    } else {
      const auto w = readArray<2>(f, "wrap modes (u, v)", wrap);
      t.wrap = {w[0], w[1]};
    }
  }
  if (const JsonNode f = member(n, "filter")) t.filter = readEnum(f, kTextureFilters, "filter");
  if (const JsonNode f = member(n, "anisotropy")) {
    t.anisotropy = readFloatAtLeast(f, 1.0);
    if (!(t.anisotropy <= 16.0f)) failAt(f, fmt::format("must be ≤ 16, got {}", t.anisotropy));
  }
  if (const JsonNode f = member(n, "scale")) {
    const auto s = readArray<2>(f, "numbers (u, v)", readFloat);
    if (s[0] == 0.0f || s[1] == 0.0f) failAt(f, "must be non-zero");
    if (!(std::fabs(s[0]) <= 1e6f && std::fabs(s[1]) <= 1e6f)) failAt(f, "magnitude must be ≤ 1e6");
    t.scale = {s[0], s[1]};
  }
  if (const JsonNode f = member(n, "offset")) {
    const auto o = readArray<2>(f, "numbers (u, v)", readFloat);
    if (!(std::fabs(o[0]) <= 1e7f && std::fabs(o[1]) <= 1e7f)) failAt(f, "magnitude must be ≤ 1e7");
    t.offset = {o[0], o[1]};
  }
  if (const JsonNode f = member(n, "rotation")) t.rotation = float(glm::radians(readFloatValue(f)));
  if (const JsonNode f = member(n, "border_color"))
    t.border = readEnum(f, kBorderColors, "border colour");
}

TextureRef readTexture(const JsonNode &n, SceneLoading &in) {
  checkFields(n, kTextureFields);
  const std::string_view source = textureSource(n);
  bool colour = true;
  if (const JsonNode f = member(n, "colorspace")) colour = readColorspace(f);
  const JsonNode src = member(n, source);
  TextureRef t;
  t.image = std::uint32_t(in.scene->images.size());
  in.scene->images.push_back(source == "image" ? readImageFile(src, in.dir, colour)
                                               : readProcedural(src, source));
  readSampling(n, t);
  return t;
}

Mapping readMapping(const JsonNode &n) {
  checkFields(n, kMappingFields);
  Mapping m;
  if (const JsonNode f = member(n, "proxy")) m.proxy = readEnum(f, kProxies, "proxy");
  if (const JsonNode f = member(n, "method")) m.method = readEnum(f, kMethods, "mapping method");
  if (const JsonNode f = member(n, "center")) m.center = readVec3(f);
  if (const JsonNode f = member(n, "axis")) m.axis = readDirection(f);
  if (const JsonNode f = member(n, "radius")) m.radius = readPositive(f);
  if (const JsonNode f = member(n, "height")) m.height = readPositive(f);
  if (const JsonNode f = member(n, "size")) {
    const auto s = readArray<2>(f, "numbers (u, v)", readPositive);
    m.size = {s[0], s[1]};
  }
  if (const JsonNode f = member(n, "per_fragment")) {
    m.perFragment = readBool(f);
    if (m.perFragment && m.method != MappingMethod::Centroid)
      failAt(f, "only the centroid method runs per fragment (the others need the ray–proxy "
                "intersection, done per vertex)");
    if (m.perFragment && m.proxy == MappingProxy::Box)
      failAt(f, "per-fragment mapping supports the plane, cylinder and sphere proxies");
  }
  return m;
}

// A coefficient in [0, 1].
float readUnit(const JsonNode &f) {
  const float v = readFloatAtLeast(f, 0.0);
  if (!(v <= 1.0f)) failAt(f, fmt::format("must be ≤ 1, got {}", v));
  return v;
}

void readRefraction(const JsonNode &f, Material &m) {
  checkFields(f, kRefractFields);
  m.refractAmount = 1.0f;
  if (const JsonNode a = member(f, "amount")) m.refractAmount = readUnit(a);
  if (const JsonNode i = member(f, "ior")) {
    m.ior = readPositive(i);
    if (!(m.ior <= 10.0f)) failAt(i, fmt::format("must be ≤ 10, got {}", m.ior));
  }
}

} // namespace

Material readMaterial(const JsonNode &n, std::string name, SceneLoading &in) {
  checkFields(n, kMaterialFields);
  Material m;
  m.name = std::move(name);
  if (const JsonNode f = member(n, "ambient")) m.ambient = readColor(f);
  if (const JsonNode f = member(n, "diffuse")) m.diffuse = readColor(f);
  if (const JsonNode f = member(n, "specular")) m.specular = readColor(f);
  if (const JsonNode f = member(n, "shininess")) m.shininess = readFloatAtLeast(f, 0.0);
  if (const JsonNode f = member(n, "specular_model"))
    m.specularModel = readEnum(f, kSpecularModels, "specular model", specularModelName);
  if (const JsonNode f = member(n, "reflect")) m.reflect = readUnit(f);
  if (const JsonNode f = member(n, "refract")) readRefraction(f, m);
  if (const JsonNode f = member(n, "fresnel")) m.fresnel = readBool(f);
  if (const JsonNode f = member(n, "emissive")) m.emissive = readColor(f);
  if (const JsonNode f = member(n, "texture")) m.texture = readTexture(f, in);
  if (const JsonNode f = member(n, "mapping")) {
    if (!m.texture) failAt(f, "needs a texture (the mapping generates its coordinates)");
    m.texture->mapping = readMapping(f);
  }
  return m;
}

void readMaterials(const JsonNode &n, std::vector<Material> &materials, MaterialIndex &index,
                   SceneLoading &in) {
  if (!n->is_object())
    failAt(n, "must be an object mapping material names to materials, got " + describeJson(*n));
  forEachMember(n, [&](const std::string &name, const JsonNode &body) {
    if (name.empty()) failAt(body, "material names must not be empty");
    index.emplace(name, std::uint32_t(materials.size()));
    materials.push_back(readMaterial(body, name, in));
  });
}

} // namespace sl
