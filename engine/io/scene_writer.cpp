#include "io/scene_writer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string_view>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "io/scene_loader.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
// ordered_json: fields are written in the order they are set, and read back in that order.
using Json = nlohmann::ordered_json;

// Thrown while writing, caught by sceneToJson and turned into an Error.
struct WriteError {
  std::string problem;
};

[[noreturn]] void fail(std::string problem) { throw WriteError{std::move(problem)}; }

// ---- values
// --------------------------------------------------------------------------------------

// The shortest decimal that reads back as `f` (fmt's float formatting), as an integer when it is
// one, so that 1.0f is written 1 and 0.1f is written 0.1 (not 0.10000000149011612).
Json number(float f) {
  const double d = std::strtod(fmt::format("{}", f).c_str(), nullptr);
  if (d == std::trunc(d) && std::fabs(d) < 1e15) return Json(std::int64_t(d));
  return Json(d);
}

Json vec(glm::vec2 v) { return Json::array({number(v.x), number(v.y)}); }
Json vec(glm::vec3 v) { return Json::array({number(v.x), number(v.y), number(v.z)}); }

// `v` stepped by `steps` floats (towards +∞ when positive).
float nudge(float v, int steps) {
  for (; steps > 0; --steps) v = std::nextafter(v, INFINITY);
  for (; steps < 0; ++steps) v = std::nextafter(v, -INFINITY);
  return v;
}

// A direction that the loader's normalisation (normalizedDirection) turns into `unit` exactly:
// `unit` itself when it is a fixed point, else the nearest such neighbour within four floats per
// component (there nearly always is one), else `unit` (then off by a rounding step).
Json direction(glm::vec3 unit) {
  if (normalizedDirection(unit) == unit) return vec(unit);
  for (int radius = 1; radius <= 4; ++radius)
    for (int x = -radius; x <= radius; ++x)
      for (int y = -radius; y <= radius; ++y)
        for (int z = -radius; z <= radius; ++z) {
          const glm::vec3 w(nudge(unit.x, x), nudge(unit.y, y), nudge(unit.z, z));
          if (glm::length(glm::dvec3(w)) > 0.0 && normalizedDirection(w) == unit) return vec(w);
        }
  return vec(unit);
}

// Degrees that the loader turns back into `radians` (it converts in double, then rounds).
Json degreesOf(float radians) {
  const double degrees = glm::degrees(double(radians));
  Json shortest = number(float(degrees));
  if (float(glm::radians(shortest.get<double>())) == radians) return shortest;
  return Json(degrees);
}

// `file` relative to `dir`, or absolute where it has no relative path (another root).
std::string relativePath(const fs::path &file, const fs::path &dir) {
  std::error_code ec;
  fs::path target = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) target = fs::absolute(file).lexically_normal();
  fs::path base = fs::weakly_canonical(fs::absolute(dir.empty() ? fs::path(".") : dir, ec), ec);
  if (ec) base = fs::absolute(dir.empty() ? fs::path(".") : dir).lexically_normal();
  const fs::path relative = target.lexically_relative(base);
  return (relative.empty() ? target : relative).generic_string();
}

std::string jsonQuoted(std::string_view name) { return Json(std::string(name)).dump(); }

bool sameTransform(const Transform &a, const Transform &b) {
  return a.position == b.position && a.rotationDegrees == b.rotationDegrees && a.scale == b.scale;
}

// ---- sections
// ------------------------------------------------------------------------------------

Json cameraJson(const Camera &c) {
  Json j = {
      {"position", vec(c.position)},    {"target", vec(c.target)},     {"up", vec(c.up)},
      {"fov_y", number(c.fovYDegrees)}, {"near", number(c.nearPlane)}, {"far", number(c.farPlane)}};
  if (c.orthographic) j["orthographic"] = true;
  if (c.orthographic || c.orthoHeight != Camera{}.orthoHeight) j["height"] = number(c.orthoHeight);
  return j;
}

Json outputJson(const Output &o) {
  Json j = Json::object();
  j["width"] = o.width;
  j["height"] = o.height;
  j["shading"] = toString(o.shading);
  j["background"] = vec(o.background);
  j["samples"] = o.samples;
  // Written only when set, so that scenes without a display transform are written as before.
  if (o.exposure != 0.0f) j["exposure"] = number(o.exposure);
  if (o.tonemap != Tonemap::None) j["tonemap"] = toString(o.tonemap);
  if (o.lightThreshold != 0.0f) j["light_threshold"] = number(o.lightThreshold);
  return j;
}

// What the scene's fields of one light say; equal lights give equal JSON.
Json lightJson(const Light &l) {
  Json j = Json::object();
  j["type"] = toString(l.type);
  if (!l.name.empty()) j["name"] = l.name;
  j["ambient"] = vec(l.ambient);
  if (l.type == LightType::Ambient) return j;
  j["diffuse"] = vec(l.diffuse);
  j["specular"] = vec(l.specular);
  if (l.type != LightType::Directional) j["position"] = vec(l.position);
  if (l.type != LightType::Point) j["direction"] = direction(l.direction);
  if (l.type != LightType::Directional) j["attenuation"] = vec(l.attenuation);
  if (l.range > 0.0f) j["range"] = number(l.range);
  if (l.type == LightType::Spot) {
    j["cutoff"] = number(l.cutoffDegrees);
    j["exponent"] = number(l.exponent);
  }
  // Settings of shadows that are off change nothing, and the format has no place for them.
  if (l.shadows.enabled)
    j["shadows"] = {{"resolution", l.shadows.resolution},
                    {"bias", number(l.shadows.bias)},
                    {"slope_bias", number(l.shadows.slopeBias)},
                    {"normal_offset", number(l.shadows.normalOffset)},
                    {"pcf", l.shadows.pcf}};
  return j;
}

class Writer {
public:
  Writer(const Scene &scene, fs::path dir) : s_(scene), dir_(std::move(dir)) {}
  Json write();

private:
  // One element of the file's `objects`: a procedural object, or a glTF placement (with its
  // objects; none for a file without meshes).
  struct Entry {
    std::optional<std::uint32_t> object;
    std::optional<std::uint32_t> model;
  };
  // Which materials go where in the file (see planMaterials).
  struct Plan {
    std::vector<std::uint32_t> section;            // written in `materials`, in this order
    std::map<std::uint32_t, std::size_t> inlineIn; // material → the entry that defines it inline
    std::optional<std::uint32_t> implicitDefault;  // left out: objects without one make it
  };
  // What the loader makes of a plan: the new materials (as the scene materials they hold) in
  // order, and each object's.
  struct Emulated {
    std::vector<std::int64_t> order;    // scene material, or kUnknown for an unedited import
    std::vector<std::int64_t> objectOf; // per scene object
    std::string problem;                // non-empty: the loader would fail, or differ
  };
  static constexpr std::int64_t kUnknown = -1;

  void groupEntries();
  std::string sectionName(std::uint32_t material) const;
  Emulated emulate(const Plan &plan) const;
  Plan planMaterials();
  std::string objectLabel(std::uint32_t i) const;

  Json lightsJson();
  Json environmentJson();
  Json textureJson(const Material &m);
  Json materialJson(const Material &m);
  Json materialRef(std::uint32_t material, std::size_t entry, bool mayOmit);
  Json entryJson(std::size_t e);
  Json imageFields(std::uint32_t image, std::string_view user);

  const Scene &s_;
  fs::path dir_;
  std::vector<Entry> entries_;
  // Scene material → (placement, imported index) for the placements' own copies.
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> own_;
  std::vector<bool> noLights_; // per placement: written with "lights": false
  Plan plan_;
};

std::string Writer::objectLabel(std::uint32_t i) const {
  const Object &o = s_.objects[i];
  return o.name.empty() ? fmt::format("objects[{}]", i)
                        : fmt::format("object {}", jsonQuoted(o.name));
}

// Placements are entered where their first object is; one without objects after the placement
// before it.
void Writer::groupEntries() {
  std::vector<bool> placed(s_.models.size(), false);
  std::uint32_t nextModel = 0;
  auto enterEmptyBefore = [&](std::uint32_t model) {
    for (; nextModel < model; ++nextModel)
      if (!placed[nextModel] && s_.models[nextModel].objectCount == 0) {
        placed[nextModel] = true;
        entries_.push_back({std::nullopt, nextModel});
      }
  };
  for (std::uint32_t i = 0; i < s_.objects.size();) {
    const Object &o = s_.objects[i];
    if (!o.model) {
      if (o.mesh.type == MeshType::Triangles)
        fail(fmt::format("{} has a triangle mesh that comes from no glTF file", objectLabel(i)));
      if (o.parent != glm::mat4(1.0f))
        fail(fmt::format("{} has a parent matrix but comes from no glTF file", objectLabel(i)));
      entries_.push_back({i, std::nullopt});
      ++i;
      continue;
    }
    const std::uint32_t p = *o.model;
    if (p >= s_.models.size()) fail(fmt::format("{}: no model {}", objectLabel(i), p));
    const ModelPlacement &m = s_.models[p];
    const std::string file = jsonQuoted(m.file.string());
    if (placed[p] || i + m.objectCount > s_.objects.size())
      fail(fmt::format("the objects placed from {} are not together", file));
    for (std::uint32_t k = i; k < i + m.objectCount; ++k) {
      const Object &ok = s_.objects[k];
      if (ok.model != p) fail(fmt::format("the objects placed from {} are not together", file));
      if (!sameTransform(ok.transform, o.transform))
        fail(fmt::format("{} has another transform than the rest of {}; a scene file places a "
                         "glTF file's objects together",
                         objectLabel(k), file));
      if (ok.shading != m.shading)
        fail(fmt::format("{} has another shading than the rest of {}", objectLabel(k), file));
    }
    enterEmptyBefore(p);
    placed[p] = true;
    entries_.push_back({i, p});
    i += m.objectCount;
  }
  enterEmptyBefore(std::uint32_t(s_.models.size()));
  for (std::uint32_t p = 0; p < s_.models.size(); ++p)
    if (!placed[p])
      fail(fmt::format("the objects of {} are missing", jsonQuoted(s_.models[p].file.string())));
}

// The name a section material is written under: an edited import's is the imported name.
std::string Writer::sectionName(std::uint32_t material) const {
  if (auto it = own_.find(material); it != own_.end())
    return s_.models[it->second.first].imported[it->second.second].name;
  return s_.materials[material].name;
}

// Follows the loader (scene_materials.cpp: readMaterials; scene_objects.cpp: readObjectMaterial;
// gltf_scene.cpp: appendModel) through the file a plan would write.
Writer::Emulated Writer::emulate(const Plan &plan) const {
  Emulated out;
  out.objectOf.assign(s_.objects.size(), kUnknown);
  std::map<std::string, std::size_t, std::less<>> index; // name → position in out.order
  for (std::uint32_t m : plan.section) {
    const std::string name = sectionName(m);
    if (!index.emplace(name, out.order.size()).second) {
      out.problem = fmt::format("two materials are named {}", jsonQuoted(name));
      return out;
    }
    out.order.push_back(m);
  }
  auto resolve = [&](std::uint32_t m, std::size_t entry, bool mayOmit) -> std::int64_t {
    if (auto it = plan.inlineIn.find(m); it != plan.inlineIn.end() && it->second == entry) {
      out.order.push_back(m);
      return m;
    }
    if (mayOmit && plan.implicitDefault == m) {
      auto [it, added] = index.emplace("default", out.order.size());
      if (added) out.order.push_back(m);
      return out.order[it->second];
    }
    auto it = index.find(s_.materials[m].name);
    if (it == index.end()) {
      out.problem = fmt::format("material {} would be unknown where it is used",
                                jsonQuoted(s_.materials[m].name));
      return kUnknown;
    }
    return out.order[it->second];
  };
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    const Entry &entry = entries_[e];
    if (!entry.model) {
      out.objectOf[*entry.object] = resolve(s_.objects[*entry.object].material, e, true);
      continue;
    }
    const ModelPlacement &p = s_.models[*entry.model];
    const std::int64_t placementMaterial = p.material ? resolve(*p.material, e, false) : kUnknown;
    std::vector<std::int64_t> imported(p.imported.size());
    for (std::size_t i = 0; i < p.imported.size(); ++i) {
      if (auto it = index.find(p.imported[i].name); it != index.end()) {
        imported[i] = out.order[it->second];
        continue;
      }
      imported[i] = p.materials[i] ? std::int64_t(*p.materials[i]) : kUnknown;
      out.order.push_back(imported[i]);
    }
    for (std::uint32_t k = 0; k < p.objectCount; ++k) {
      const std::uint32_t object = *entry.object + k;
      const std::uint32_t before = s_.objects[object].material;
      std::int64_t after = placementMaterial;
      if (!p.material) {
        // The imported material the object had: its own copy, or one replaced by name.
        if (auto it = own_.find(before); it != own_.end())
          after = imported[it->second.second];
        else
          for (std::size_t i = 0; i < p.imported.size() && after == kUnknown; ++i)
            if (!p.materials[i] && p.imported[i].name == s_.materials[before].name)
              after = imported[i];
      }
      out.objectOf[object] = after;
    }
  }
  if (out.problem.empty())
    for (std::uint32_t i = 0; i < s_.objects.size(); ++i) {
      const std::int64_t got = out.objectOf[i];
      if (got == kUnknown ||
          !(s_.materials[std::size_t(got)] == s_.materials[s_.objects[i].material]))
        out.problem = fmt::format("{} would get another material (the scene's materials and a "
                                  "glTF file's clash by name)",
                                  objectLabel(i));
    }
  return out;
}

// Decides where each material is written so that the loader rebuilds the scene's material list in
// its order: materials the loader made while reading objects (inline ones, the implicit
// "default") are written that way again, imported ones are left to the glTF file unless edited.
Writer::Plan Writer::planMaterials() {
  for (std::uint32_t p = 0; p < s_.models.size(); ++p)
    for (std::uint32_t i = 0; i < s_.models[p].materials.size(); ++i)
      if (const auto m = s_.models[p].materials[i]) own_[*m] = {p, i};
  // Who refers to each material: entries by index.
  std::vector<std::vector<std::size_t>> users(s_.materials.size());
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    const Entry &entry = entries_[e];
    std::optional<std::uint32_t> m;
    if (!entry.model)
      m = s_.objects[*entry.object].material;
    else
      m = s_.models[*entry.model].material;
    if (m && *m < s_.materials.size()) users[*m].push_back(e);
  }
  for (const Object &o : s_.objects)
    if (o.material >= s_.materials.size())
      fail(fmt::format("an object refers to material {} of {}", o.material, s_.materials.size()));

  Plan base;
  std::optional<std::uint32_t> defaultCandidate;
  std::vector<std::uint32_t> edited;
  for (std::uint32_t m = 0; m < s_.materials.size(); ++m) {
    const Material &mat = s_.materials[m];
    if (auto it = own_.find(m); it != own_.end()) {
      const auto [p, i] = it->second;
      if (!(mat == s_.models[p].imported[i])) edited.push_back(m);
      continue;
    }
    if (users[m].size() == 1 && mat.name == fmt::format("objects[{}].material", users[m][0])) {
      base.inlineIn[m] = users[m][0];
      continue;
    }
    if (!defaultCandidate && mat == Material{.name = "default"}) defaultCandidate = m;
    base.section.push_back(m);
  }
  base.section.insert(base.section.end(), edited.begin(), edited.end());
  std::vector<Plan> plans;
  if (defaultCandidate) {
    Plan implicit = base;
    implicit.implicitDefault = defaultCandidate;
    std::erase(implicit.section, *defaultCandidate);
    plans.push_back(std::move(implicit));
  }
  plans.push_back(base);
  Plan named = base; // no inline materials
  for (const auto &[m, e] : base.inlineIn) named.section.push_back(m);
  named.inlineIn.clear();
  std::sort(named.section.begin(), named.section.end(), [&](std::uint32_t a, std::uint32_t b) {
    return own_.count(a) != own_.count(b) ? own_.count(a) < own_.count(b) : a < b;
  });
  plans.push_back(std::move(named));

  std::vector<std::int64_t> identity(s_.materials.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = std::int64_t(i);
  std::optional<std::size_t> valid;
  std::string problem;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const Emulated e = emulate(plans[k]);
    if (!e.problem.empty()) {
      if (problem.empty()) problem = e.problem;
      continue;
    }
    if (e.order == identity) return plans[k];
    if (!valid) valid = k;
  }
  if (!valid) fail(problem);
  return plans[*valid];
}

// The texture-source fields of an image (TextureImage::source) with its file relative to the new
// file's folder; `user` names what needs it in the error.
Json Writer::imageFields(std::uint32_t image, std::string_view user) {
  if (image >= s_.images.size()) fail(fmt::format("{}: no image {}", user, image));
  const TextureImage &img = s_.images[image];
  if (img.source.empty())
    fail(fmt::format("{}: its image ({}) has no file of its own (it is embedded in a glTF file or "
                     "was made in code), and a scene file can only name image files and "
                     "procedural patterns",
                     user, img.name));
  Json fields = Json::parse(img.source);
  if (fields.contains("image"))
    fields["image"] = relativePath(fields["image"].get<std::string>(), dir_);
  return fields;
}

Json Writer::textureJson(const Material &m) {
  const TextureRef &t = *m.texture;
  Json j = imageFields(t.image, fmt::format("material {}", jsonQuoted(m.name)));
  const TextureRef defaults;
  if (t.wrap[0] == t.wrap[1]) {
    if (t.wrap[0] != defaults.wrap[0]) j["wrap"] = toString(t.wrap[0]);
  } else {
    j["wrap"] = Json::array({toString(t.wrap[0]), toString(t.wrap[1])});
  }
  if (t.filter != defaults.filter) j["filter"] = toString(t.filter);
  if (t.anisotropy != defaults.anisotropy) j["anisotropy"] = number(t.anisotropy);
  if (t.border != defaults.border) j["border_color"] = toString(t.border);
  if (t.scale != defaults.scale) j["scale"] = vec(t.scale);
  if (t.offset != defaults.offset) j["offset"] = vec(t.offset);
  if (t.rotation != defaults.rotation) j["rotation"] = degreesOf(t.rotation);
  return j;
}

Json mappingJson(const Mapping &m) {
  Json j = {{"proxy", toString(m.proxy)}, {"method", toString(m.method)},
            {"center", vec(m.center)},    {"axis", direction(m.axis)},
            {"radius", number(m.radius)}, {"height", number(m.height)},
            {"size", vec(m.size)}};
  if (m.perFragment) j["per_fragment"] = true;
  return j;
}

Json Writer::materialJson(const Material &m) {
  const Material defaults;
  Json j = Json::object();
  j["ambient"] = vec(m.ambient);
  j["diffuse"] = vec(m.diffuse);
  j["specular"] = vec(m.specular);
  j["shininess"] = number(m.shininess);
  if (m.specularModel != defaults.specularModel)
    j["specular_model"] = m.specularModel == SpecularModel::Blinn ? "blinn" : "phong";
  if (m.reflect != defaults.reflect) j["reflect"] = number(m.reflect);
  // The loader's refraction defaults to amount 1 once the object is there.
  if (m.refractAmount != defaults.refractAmount || m.ior != defaults.ior)
    j["refract"] = {{"amount", number(m.refractAmount)}, {"ior", number(m.ior)}};
  if (m.fresnel) j["fresnel"] = true;
  if (m.emissive != defaults.emissive) j["emissive"] = vec(m.emissive);
  if (m.texture) {
    j["texture"] = textureJson(m);
    if (m.texture->mapping) j["mapping"] = mappingJson(*m.texture->mapping);
  }
  return j;
}

// An entry's "material": inline, by name, or (mayOmit, the implicit default) nothing.
Json Writer::materialRef(std::uint32_t material, std::size_t entry, bool mayOmit) {
  if (auto it = plan_.inlineIn.find(material); it != plan_.inlineIn.end() && it->second == entry)
    return materialJson(s_.materials[material]);
  if (mayOmit && plan_.implicitDefault == material) return nullptr;
  return s_.materials[material].name;
}

void writeTransform(Json &j, const Transform &t) {
  const Transform defaults;
  if (t.position != defaults.position) j["position"] = vec(t.position);
  if (t.rotationDegrees != defaults.rotationDegrees) j["rotation"] = vec(t.rotationDegrees);
  if (t.scale != defaults.scale) j["scale"] = vec(t.scale);
}

Json meshJson(const MeshDesc &m) {
  Json j = Json::object();
  j["type"] = toString(m.type);
  switch (m.type) {
  case MeshType::Sphere:
    j["radius"] = number(m.radius);
    j["segments"] = m.segments;
    j["rings"] = m.rings;
    break;
  case MeshType::Icosphere:
    j["radius"] = number(m.radius);
    j["subdivisions"] = m.subdivisions;
    break;
  case MeshType::Plane:
    j["size"] = vec(m.planeSize);
    j["subdivisions"] = Json::array({m.planeSubdivisions.x, m.planeSubdivisions.y});
    break;
  case MeshType::Cube:
    j["size"] = number(m.size);
    break;
  case MeshType::Cylinder:
  case MeshType::Cone:
    j["radius"] = number(m.radius);
    j["height"] = number(m.height);
    j["segments"] = m.segments;
    break;
  case MeshType::Torus:
    j["radius"] = number(m.radius);
    j["tube"] = number(m.tube);
    j["segments"] = m.segments;
    j["rings"] = m.rings;
    break;
  case MeshType::Triangles: // placements are written by entryJson
    break;
  }
  return j;
}

Json Writer::entryJson(std::size_t e) {
  const Entry &entry = entries_[e];
  Json j = Json::object();
  if (!entry.model) {
    const Object &o = s_.objects[*entry.object];
    if (!o.name.empty()) j["name"] = o.name;
    j["mesh"] = meshJson(o.mesh);
    if (Json m = materialRef(o.material, e, true); !m.is_null()) j["material"] = std::move(m);
    writeTransform(j, o.transform);
    if (o.shading) j["shading"] = toString(*o.shading);
    return j;
  }
  const ModelPlacement &p = s_.models[*entry.model];
  if (!p.name.empty()) j["name"] = p.name;
  j["mesh"] = {{"type", "gltf"}, {"path", relativePath(p.file, dir_)}};
  if (noLights_[*entry.model]) j["mesh"]["lights"] = false;
  if (p.material) j["material"] = materialRef(*p.material, e, false);
  if (p.objectCount > 0) writeTransform(j, s_.objects[*entry.object].transform);
  if (p.shading) j["shading"] = toString(*p.shading);
  return j;
}

// The scene's lights less those its glTF placements add again; when those were edited or
// removed, all of them, and the placements leave theirs out.
Json Writer::lightsJson() {
  noLights_.assign(s_.models.size(), false);
  std::vector<Json> imported;
  for (std::size_t p = 0; p < s_.models.size(); ++p) {
    noLights_[p] = !s_.models[p].lightsImported && !s_.models[p].lights.empty();
    if (s_.models[p].lightsImported)
      for (const Light &l : s_.models[p].lights) imported.push_back(lightJson(l));
  }
  std::vector<Json> all;
  for (const Light &l : s_.lights) all.push_back(lightJson(l));
  const bool asImported = all.size() >= imported.size() &&
                          std::equal(imported.begin(), imported.end(), all.end() - imported.size());
  if (asImported) {
    all.resize(all.size() - imported.size());
  } else {
    for (std::size_t p = 0; p < s_.models.size(); ++p) noLights_[p] = !s_.models[p].lights.empty();
  }
  return Json(all);
}

Json Writer::environmentJson() {
  const Environment &env = s_.environment;
  Json j = Json::object();
  if (env.type == EnvironmentType::Sky) {
    j["type"] = "sky";
    j["zenith"] = vec(env.zenith);
    j["horizon"] = vec(env.horizon);
    j["ground"] = vec(env.ground);
    return j;
  }
  const Json fields = imageFields(env.image, "the environment");
  if (fields.contains("faces")) {
    // A cube environment: its image was resampled from six face files (cube_faces.h), which the
    // source records and which are written back instead of the pixels.
    j["type"] = "cube";
    Json faces = Json::object();
    for (const auto &face : fields.at("faces").items())
      faces[face.key()] = relativePath(face.value().get<std::string>(), dir_);
    j["faces"] = std::move(faces);
  } else {
    if (!fields.contains("image")) fail("the environment: its image is not from a file");
    j["type"] = "image";
    j["image"] = fields["image"];
  }
  j["colorspace"] = fields["colorspace"];
  j["intensity"] = number(env.intensity);
  return j;
}

Json Writer::write() {
  groupEntries();
  plan_ = planMaterials();
  Json root = Json::object();
  root["camera"] = cameraJson(s_.camera);
  root["output"] = outputJson(s_.output);
  if (s_.environment.enabled) root["environment"] = environmentJson();
  root["lights"] = lightsJson();
  Json materials = Json::object();
  for (std::uint32_t m : plan_.section) materials[sectionName(m)] = materialJson(s_.materials[m]);
  root["materials"] = std::move(materials);
  Json objects = Json::array();
  for (std::size_t e = 0; e < entries_.size(); ++e) objects.push_back(entryJson(e));
  root["objects"] = std::move(objects);
  return root;
}

// ---- text
// ----------------------------------------------------------------------------------------

// Arrays of numbers (and of arrays of numbers, such as colour pairs) on one line.
bool isFlat(const Json &j) {
  return std::all_of(j.begin(), j.end(), [](const Json &e) {
    return e.is_primitive() || (e.is_array() && std::all_of(e.begin(), e.end(), [](const Json &x) {
                                  return x.is_primitive();
                                }));
  });
}

void print(std::string &out, const Json &j, int indent) {
  const std::string pad(std::size_t(indent), ' '), inner(std::size_t(indent) + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it != j.begin()) out += ",\n";
      out += inner + Json(it.key()).dump() + ": ";
      print(out, it.value(), indent + 2);
    }
    out += "\n" + pad + "}";
  } else if (j.is_array() && !j.empty()) {
    if (isFlat(j)) {
      out += "[";
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (it != j.begin()) out += ", ";
        print(out, *it, 0);
      }
      out += "]";
      return;
    }
    out += "[\n";
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it != j.begin()) out += ",\n";
      out += inner;
      print(out, *it, indent + 2);
    }
    out += "\n" + pad + "]";
  } else {
    out += j.dump();
  }
}

} // namespace

Result<std::string> sceneToJson(const Scene &scene, const fs::path &file) {
  try {
    const Json json = Writer(scene, file.parent_path()).write();
    std::string text;
    print(text, json, 0);
    return text + "\n";
  } catch (const WriteError &e) {
    return Error{fmt::format("{}: {}", file.string(), e.problem)};
  } catch (const std::exception &e) { // nlohmann: a string that is not UTF-8
    return Error{fmt::format("{}: cannot write the scene: {}", file.string(), e.what())};
  }
}

Result<void> saveScene(const Scene &scene, const fs::path &file) {
  Result<std::string> text = sceneToJson(scene, file);
  if (!text) return text.error();
  Result<Scene> reloaded = parseScene(*text, file);
  if (!reloaded)
    return Error{fmt::format("{}: the written scene would not load: {}", file.string(),
                             reloaded.error().message)};
  if (reloaded->objects.size() != scene.objects.size() ||
      reloaded->lights.size() != scene.lights.size())
    return Error{fmt::format("{}: the written scene would load with {} objects and {} lights, not "
                             "{} and {}",
                             file.string(), reloaded->objects.size(), reloaded->lights.size(),
                             scene.objects.size(), scene.lights.size())};
  return writeFileAtomically(file, *text, ExistingFile::Keep);
}

fs::path editedScenePath(const fs::path &source) {
  const fs::path dir = source.empty() ? fs::path() : source.parent_path();
  const std::string stem = source.empty() ? "scene" : source.stem().string();
  std::error_code ec;
  for (std::uint32_t n = 1;; ++n) {
    const fs::path candidate = dir / (n == 1 ? fmt::format("{}-edited.json", stem)
                                             : fmt::format("{}-edited-{}.json", stem, n));
    if (!fs::exists(candidate, ec)) return candidate;
  }
}

Result<fs::path> saveEditedScene(const Scene &scene) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path file = editedScenePath(scene.source);
    Result<void> saved = saveScene(scene, file);
    std::error_code ec;
    if (saved) return file;
    if (!fs::exists(file, ec)) return saved.error(); // else another writer took the name: next
  }
  return Error{fmt::format("{}: no free name for the edited scene", scene.source.string())};
}

} // namespace sl
