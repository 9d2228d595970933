// libFuzzer target: glTF and GLB bytes (sl::importGltfMemory). Any input must import or fail with
// a one-line error; no crash, hang, or sanitizer report (scripts/fuzz.sh). A model that imports
// must also keep the importer's promises (docs/gltf.md), checked here.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "fuzz_check.h"
#include "io/gltf_import.h"

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void checkModel(const sl::GltfModel &m) {
  using sl::fuzz::violated;
  const sl::Scene &s = m.scene;
  for (const sl::Object &o : s.objects) {
    if (o.mesh.meshIndex >= s.meshes.size()) violated("mesh index out of range", o.name);
    if (o.material >= s.materials.size()) violated("material index out of range", o.name);
    for (int c = 0; c < 4; ++c)
      if (!finite(glm::vec3(o.parent[c])) || !std::isfinite(o.parent[c][3]))
        violated("non-finite node matrix", o.name);
    const sl::Mesh &mesh = s.meshes[o.mesh.meshIndex];
    if (mesh.indices.empty() || mesh.indices.size() % 3) violated("not a triangle list", o.name);
    for (std::uint32_t i : mesh.indices)
      if (i >= mesh.vertices.size()) violated("vertex index out of range", o.name);
    for (const sl::Vertex &v : mesh.vertices)
      if (!finite(v.position) || !(std::fabs(glm::length(v.normal) - 1.0f) < 1e-3f) ||
          !std::isfinite(v.uv.x) || !std::isfinite(v.uv.y))
        violated("bad vertex", fmt::format("{}: normal length {}", o.name, glm::length(v.normal)));
  }
  for (const sl::Material &mat : s.materials)
    if (mat.texture && mat.texture->image >= s.images.size())
      violated("image out of range", mat.name);
  for (const sl::Camera &c : m.cameras)
    if (!(c.nearPlane > 0.0f && c.farPlane > c.nearPlane) || !finite(c.position) ||
        !(c.fovYDegrees > 0.0f && c.fovYDegrees < 180.0f) || !(c.orthoHeight > 0.0f))
      violated("bad camera",
               fmt::format("near {} far {} fov {}", c.nearPlane, c.farPlane, c.fovYDegrees));
  for (const sl::Light &l : s.lights)
    if (!finite(l.position) || !finite(l.direction) || !finite(l.diffuse) ||
        !std::isfinite(l.exponent) || !(l.cutoffDegrees >= 0.0f && l.cutoffDegrees <= 180.0f))
      violated("bad light", l.name);
  for (const std::string &w : m.warnings)
    if (w.find('\n') != std::string::npos) violated("a warning has several lines", w);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const sl::Result<sl::GltfModel> model = sl::importGltfMemory(data, size, "fuzz.gltf");
  if (model.ok())
    checkModel(model.value());
  else
    sl::fuzz::checkError(model.error(), "fuzz.gltf");
  return 0;
}
