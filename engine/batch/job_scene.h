#pragma once
// What one batch job renders: its scene with the job's overrides applied and the camera of every
// frame of its animation (docs/batch.md). Pure CPU work, done once per job before anything is
// uploaded; the renderer then needs only Scene::camera changed per frame.
#include <cstdint>
#include <vector>

#include "batch/job_file.h"
#include "core/result.h"
#include "io/load_options.h"
#include "scene/scene.h"

namespace sl {

struct JobScene {
  Scene scene;                 // overrides applied (size, lights, materials, camera)
  std::vector<Camera> cameras; // one per frame (BatchJob::frames); frame 0 of a turntable is
                               // scene.camera itself
};

// Loads the job's scene and applies its overrides. Camera, lights and materials are applied to
// the scene file's JSON before the scene loader reads it, so they follow the scene format exactly
// and are checked like a scene file: "camera" fields replace the scene's; "lights" replace the
// scene's list; "materials" name materials of the scene's "materials" section (or "default") and
// their fields replace those of that material. Then the size and samples; then the command line's
// -D overrides (`load.overrides`, io/scene_overrides.h), applied to the same JSON after all of the
// job's (the job's size and samples are written into its "output" first), so the command line
// wins. Then the animation, from the camera so made: a turntable rotates it, a camera path's keys
// replace the fields they give.
// Fails with a one-line message naming the file and field for: a scene that does not load; a glTF
// scene with overrides or -D; an unknown material; an override, -D or camera-path camera the
// scene loader rejects (a -D's messages name it and the scene file, as `render`'s do). Whether
// the device supports the sample count is the caller's check. `load` also says where glTF models
// may read their files (the job's "asset_root" or --asset-root).
Result<JobScene> prepareJobScene(const JobFile &file, const BatchJob &job,
                                 const LoadOptions &load = {});

// The turntable camera at `frame`: position and up rotated about the axis through the target by
// degrees·frame/frames (right-handed: counter-clockwise seen from the axis tip). Frame 0 returns
// `base` unchanged, bit for bit.
Camera turntableCamera(const Camera &base, const Turntable &turntable, std::uint32_t frame);

// The camera at `frame` of `frames` on a path through `keys` (at least one): position, target,
// up, fov_y, near and far interpolated linearly, frame f at key position f·(K−1)/(frames−1), so
// the first frame is the first key and the last frame the last key.
Camera cameraPathCamera(const std::vector<Camera> &keys, std::uint32_t frames, std::uint32_t frame);

} // namespace sl
