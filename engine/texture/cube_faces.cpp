#include "texture/cube_faces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "texture/texture_image.h"
#include "texture/texture_sampler.h"

namespace sl {

CubeFaceCoord cubeFaceCoord(glm::dvec3 d) {
  const glm::dvec3 a = glm::abs(d);
  CubeFace face;
  double sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0.0 ? CubeFace::PositiveX : CubeFace::NegativeX;
    sc = d.x >= 0.0 ? -d.z : d.z;
    tc = -d.y;
    ma = a.x;
  } else if (a.y >= a.z) {
    face = d.y >= 0.0 ? CubeFace::PositiveY : CubeFace::NegativeY;
    sc = d.x;
    tc = d.y >= 0.0 ? d.z : -d.z;
    ma = a.y;
  } else {
    face = d.z >= 0.0 ? CubeFace::PositiveZ : CubeFace::NegativeZ;
    sc = d.z >= 0.0 ? d.x : -d.x;
    tc = -d.y;
    ma = a.z;
  }
  return {face, glm::dvec2(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))};
}

glm::dvec3 equirectDirection(glm::dvec2 uv) {
  const double phi = 2.0 * std::numbers::pi * (uv.x - 0.5);
  const double theta = std::numbers::pi * uv.y;
  return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

glm::uvec2 equirectSizeForCubeFace(std::uint32_t faceSize) {
  std::uint64_t h = std::min<std::uint64_t>(2 * std::uint64_t(faceSize), kMaxTextureExtent / 2);
  while (h > 1 && 2 * h * h > kMaxTextureTexels) --h;
  return {std::uint32_t(2 * h), std::uint32_t(h)};
}

std::optional<CubeFacesProblem> checkCubeFaces(const std::array<TextureImage, 6> &faces) {
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const TextureImage &f = faces[k];
    const CubeFace face = CubeFace(k);
    if (Result<void> valid = checkTextureImage(f); !valid) return {{face, valid.error().message}};
    if (f.width != f.height)
      return {{face,
               fmt::format("{} is {}x{}; a cube face must be square", f.name, f.width, f.height)}};
    const TextureImage &first = faces[0];
    if (f.width != first.width)
      return {{face, fmt::format("{} is {}x{}, but faces.{} is {}x{}; the six faces must be the "
                                 "same size",
                                 f.name, f.width, f.height, kCubeFaceNames[0], first.width,
                                 first.height)}};
  }
  return std::nullopt;
}

Result<TextureImage> cubeFacesToEquirect(const std::array<TextureImage, 6> &faces) {
  if (auto problem = checkCubeFaces(faces))
    return Error{
        fmt::format("faces.{}: {}", kCubeFaceNames[std::size_t(problem->face)], problem->message)};
  std::array<CpuTexture, 6> decoded;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    Result<CpuTexture> t = makeCpuTexture(faces[k], false);
    if (!t) return Error{fmt::format("faces.{}: {}", kCubeFaceNames[k], t.error().message)};
    decoded[k] = std::move(*t);
  }
  // The faces' own sampler: bilinear on the base level, clamped to each face's edge.
  const SamplerDesc faceSampler{.wrap = {WrapMode::Clamp, WrapMode::Clamp},
                                .filter = TextureFilter::Linear};
  const glm::uvec2 size = equirectSizeForCubeFace(faces[0].width);
  TextureImage out;
  out.name = fmt::format("cube faces {}", faces[0].name);
  out.width = size.x;
  out.height = size.y;
  out.encoding = TextureImage::Encoding::Float32;
  out.floats.resize(std::size_t(size.x) * size.y * 4);
  for (std::uint32_t j = 0; j < size.y; ++j)
    for (std::uint32_t i = 0; i < size.x; ++i) {
      // Texel centres, as environment.h's equirectUv addresses them (texture_sampler.h).
      const glm::dvec2 uv((i + 0.5) / size.x, (j + 0.5) / size.y);
      const CubeFaceCoord c = cubeFaceCoord(equirectDirection(uv));
      const glm::vec4 v =
          sampleTexture(decoded[std::size_t(c.face)], faceSampler, glm::vec2(c.st), 0.0f);
      std::copy_n(&v.x, 4, &out.floats[(std::size_t(j) * size.x + i) * 4]);
    }
  return out;
}

std::string cubeFacesSource(const std::array<std::filesystem::path, 6> &paths, bool colour) {
  nlohmann::ordered_json faces = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < paths.size(); ++k)
    faces[std::string(kCubeFaceNames[k])] = paths[k].string();
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  fields["faces"] = std::move(faces);
  fields["colorspace"] = colour ? "srgb" : "linear";
  return fields.dump();
}

} // namespace sl
