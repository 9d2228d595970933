#pragma once
// Writes a scene back as a scene file (docs/scene-format.md) that loadSceneFile reads to an equal
// scene: the viewer's Ctrl+S (docs/viewer.md). Every float is written as the shortest decimal that
// reads back as the same float, and directions as values that the loader's normalisation turns
// back into the same unit vector, so a scene that was loaded from a file round-trips exactly
// (tests/test_scene_writer.cpp).
//
// What the scene came from decides what is written (the provenance the loader records):
// - images by their files or procedural patterns (TextureImage::source), with paths relative to
//   the new file's folder (absolute where there is no relative path);
// - glTF files by one `"mesh": {"type": "gltf"}` object per placement (Scene::models), with the
//   placement's name, material, shading and transform; its imported materials and lights are not
//   written while they are as the file defines them. An edited imported material is written as a
//   material of the same name (which replaces it, as the loader does); edited or removed imported
//   lights make every light written, and the placements `"lights": false`;
// - a material an object defined inline stays inline, and the built-in "default" stays implicit,
//   so that materials keep their order.
// Where a scene file cannot say what the scene holds (an edited material whose texture is
// embedded in a glTF file, objects of one glTF placement moved apart, a triangle mesh from no
// file), the result is an error naming it, never a file that loads as a different scene.
#include <filesystem>
#include <string>

#include "core/result.h"
#include "scene/scene.h"

namespace sl {

// The text of a scene file for `scene` that is to be written at `file` (only its folder matters:
// paths inside are relative to it). Pretty-printed JSON, two-space indents, number arrays on one
// line. Errors are one line: "FILE: what cannot be written".
Result<std::string> sceneToJson(const Scene &scene, const std::filesystem::path &file);

// sceneToJson, then the text is loaded once from where it will be (so that a file that would not
// load, or would load as another scene's objects, is never written), then written atomically to
// `file`, never over an existing file.
Result<void> saveScene(const Scene &scene, const std::filesystem::path &file);

// Where a save of an edited scene goes: the first of DIR/STEM-edited.json, DIR/STEM-edited-2.json,
// … that does not exist, for a scene loaded from DIR/STEM.EXT (a scene file or a glTF model);
// "scene-edited.json" in the working directory for a scene made in code.
std::filesystem::path editedScenePath(const std::filesystem::path &source);

// saveScene at editedScenePath(scene.source) (the next free name if that one appears meanwhile);
// returns the path written.
Result<std::filesystem::path> saveEditedScene(const Scene &scene);

} // namespace sl
