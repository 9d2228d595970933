#pragma once
// How the glTF import (gltf_import.cpp and its stages, gltf_*.h) fails and words its messages.
// Every stage throws ImportError; importGltf returns it as one line prefixed by the file name.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sl::gltf {

struct ImportError {
  std::string message; // without the file name, which the import's boundary prepends
};

[[noreturn]] void fail(std::string message);

// tinygltf's and the decoders' messages, which may span lines, as one line ("unknown error" when
// empty).
std::string libraryMessage(std::string_view text);

// A name from the file, fit for a one-line message: quoted, control characters replaced by '?',
// cut after `maxShown` characters.
std::string nameForMessage(std::string_view name, std::size_t maxShown = 60);

// "1 byte", "2 bytes"; `words` is the plural where adding "s" is wrong ("vertices").
std::string plural(std::uint64_t n, std::string_view word, std::string_view words = {});

} // namespace sl::gltf
