#pragma once
// Whether the GpuScene uploaded from one scene serves another: a batch's consecutive jobs on one
// scene share an upload (docs/batch.md). The answer comes from the two Scene values, compared in
// every field (Scene::operator==) except those uploadScene does not read, which are replaced by
// the next scene's first. So a field added to Scene later, or newly read by uploadScene, is
// compared too: a difference in it costs an upload, never a stale one.
#include <cstddef>
#include <optional>

#include "render/gpu_scene.h"
#include "render/gpu_session.h"
#include "scene/scene.h"

namespace sl {

enum class SceneReuse {
  None,      // upload the next scene
  Whole,     // the upload serves it as it is
  Materials, // ... once refreshMaterials has rewritten the draws' packed materials
};

// What uploadScene does not read, and so is not compared: the camera and the lights (updateFrame
// writes them each frame), except the shadow layout the lights make (the shadow maps' size and
// layers, which pipelines compile in), which must be equal; the output's size and sample count
// (the target's, useTarget); its exposure and tonemap (the frame block and the pipelines' key,
// each frame); and each material's values that the draws carry (packMaterial's
// inputs and the specular model: refreshMaterials rewrites them). A material's texture, and every
// other field, must be equal. `uploaded` is the scene the GpuScene was uploaded from, consumed.
SceneReuse sceneReuse(Scene uploaded, const Scene &next);

// Every draw's packed material and specular model from `scene`'s materials (SceneReuse::Materials).
void refreshMaterials(GpuScene &s, const Scene &scene);

// A session's upload shared by the scenes rendered one after another: a batch's jobs, the frames
// of the Python module's Renderer (python/).
struct SharedUpload {
  std::optional<Scene> scene; // what the session's GpuScene was uploaded from
  std::size_t uploads = 0, reuses = 0;
};

// Makes the session's GpuScene serve `scene`: uploads it, unless the upload of shared.scene serves
// it (sceneReuse: the same scene apart from the camera, size, samples, lights with the same shadow
// layout, or material values the draws carry). Returns the scene, now held by `shared`.
Scene &useSharedScene(GpuSession &session, SharedUpload &shared, Scene scene);

} // namespace sl
