#pragma once
// Reading glTF accessors from tinygltf's model, every byte range checked (the schema check
// guarantees the indices; the ranges are checked here, against the buffers tinygltf loaded).
#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace sl::gltf {

// An accessor's elements, `components` values each (its type must have that many), with sparse
// substitution applied; `where` names what reads it in messages. T is float for attributes and
// std::uint32_t for indices. Normalized integers map to [0, 1] or [-1, 1] (glTF 2.0, 3.11).
template <class T>
std::vector<T> readAccessor(const tinygltf::Model &model, int index, int components,
                            const std::string &where);

extern template std::vector<float> readAccessor(const tinygltf::Model &, int, int,
                                                const std::string &);
extern template std::vector<std::uint32_t> readAccessor(const tinygltf::Model &, int, int,
                                                        const std::string &);

} // namespace sl::gltf
