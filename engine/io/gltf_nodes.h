#pragma once
// The glTF node hierarchy: world matrices (after checking that the nodes form disjoint trees),
// the objects of mesh nodes, and the cameras and KHR_lights_punctual lights nodes carry.
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "io/gltf_convert.h"

namespace sl::gltf {

// World matrices of the nodes in scene `scene` (nullopt for the others), root first, without
// recursion (a deep hierarchy must not exhaust the stack).
std::vector<std::optional<glm::dmat4>> worldMatrices(const tinygltf::Model &model, int scene);

// The objects of a mesh node: one per triangle primitive.
void importMeshNode(Converter &cv, int index, const glm::dmat4 &world);

// Converter::out's bounds over every imported vertex in world space.
void computeBounds(Converter &cv);

// The node's camera (needs the bounds, for an infinite perspective) and light, if it has them.
void importCamera(Converter &cv, int nodeIndex, const glm::dmat4 &world);
void importLight(Converter &cv, int nodeIndex, const glm::dmat4 &world);

} // namespace sl::gltf
