#pragma once
// glTF mesh primitives as shadelab meshes: triangle lists from glTF's modes, normals given or
// flat, each mesh built once per (mesh, primitive, uv set) and shared by every instance.
#include <cstdint>
#include <string>
#include <string_view>

#include "io/gltf_convert.h"

namespace sl::gltf {

std::string_view modeName(int mode); // "points", "triangle strips", ...
bool isTriangleMode(int mode);

// "mesh 3", or "mesh 'name' (3)".
std::string meshLabel(const tinygltf::Model &model, int mesh);

// The scene mesh of one primitive with the given uv set: built on first use.
std::uint32_t primitiveMesh(Converter &cv, int mesh, int primitive, int uvSet);

} // namespace sl::gltf
