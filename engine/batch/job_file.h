#pragma once
// A batch job file (docs/batch.md): JSON with comments listing renders. Each job is a scene with
// optional overrides (camera, lights, materials, size), one or more shading methods and an
// animation (a turntable or a camera path), written to files named by an output pattern such as
// "out/{job}_{shading}_{frame:04}.png".
//
// The file alone fixes the list of work items (job, shading, frame, output path) and its order, so
// any worker can compute the same list and take its own slice (--shard I/N) with no coordinator.
//
// Errors are one line, "FILE: FIELD.PATH: problem", like the scene loader's, e.g.
//   jobs.json: jobs[1].turntable.frames: must be ≥ 1, got 0
// The file's structure is checked here; what needs the scene (camera and material overrides,
// camera-path cameras) is checked when the job starts (job_scene.h) and fails only that job.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/scene.h"

namespace sl {

inline constexpr std::uint32_t kMaxBatchFrames = 1000000; // per job: a typo must not ask for 10⁹

// The camera rotates about `axis` through its target by `degrees`·frame/frames: frame 0 is the
// job's own camera and the last frame stops one step short of a full turn (so the animation loops).
struct Turntable {
  std::uint32_t frames = 1;
  glm::vec3 axis{0.0f, 1.0f, 0.0f}; // unit, world space; right-handed rotation
  float degrees = 360.0f;
};

// One camera-path key: the fields given replace those of the job's camera (scene + override);
// the JSON text of a "camera" object, checked when the job starts.
struct CameraKey {
  std::string json;
};

// One element of the file's "shading": a method, or the objects' own (the file gave none).
using JobShading = std::optional<ShadingMethod>;

// An output pattern, checked and split once: literal text and placeholders.
struct OutputPattern {
  enum class Field { Literal, Job, Index, Scene, Shading, Frame };
  struct Part {
    Field field = Field::Literal;
    std::string text;        // Literal only
    std::uint32_t width = 0; // Index, Frame: zero-padded to this many digits ({frame:04})
  };
  std::string text; // as written
  std::vector<Part> parts;
  bool uses(Field f) const;
};

struct BatchJob {
  std::uint32_t index = 0;
  std::string name;            // "" when the file gives none
  std::string label;           // what {job} expands to: the name, else the index
  std::string fieldPath;       // "jobs[2]", for messages
  std::filesystem::path scene; // resolved against the job file's folder
  // Where the glTF models the scene places may read their files ("asset_root", resolved against
  // the job file's folder; --asset-root overrides it); empty: each model's own folder.
  std::filesystem::path assetRoot;
  OutputPattern output; // relative patterns resolve against the output root
  std::vector<JobShading> shadings{std::nullopt};
  std::optional<glm::uvec2> size;       // overrides the scene's output size
  std::optional<std::uint32_t> samples; // MSAA samples; overrides the scene's output.samples
  bool linear = false;                  // 8-bit outputs hold clamped linear values, not sRGB
  std::optional<float> exposure;        // overrides the scene's output.exposure (stops)
  std::optional<Tonemap> tonemap;       // overrides the scene's output.tonemap
  std::optional<Turntable> turntable;
  std::vector<CameraKey> cameraPath; // empty: no camera path
  std::uint32_t frames = 1;          // frames of the animation; 1 for a still
  // Overrides in the scene file's schema, kept as JSON text and applied to the scene's JSON before
  // the scene loader reads it (job_scene.h); "" when the job has none.
  std::string cameraOverride;    // object: these camera fields replace the scene's
  std::string lightsOverride;    // array: replaces the scene's lights (checked here already)
  std::string materialsOverride; // object: material name -> fields that replace the scene's
};

struct JobFile {
  std::filesystem::path path;      // as given
  std::filesystem::path directory; // its folder: scenes (and, by default, outputs) resolve here
  std::vector<BatchJob> jobs;
};

Result<JobFile> loadJobFile(const std::filesystem::path &path);
// `source` names the text in messages; relative paths in it resolve against source's folder.
Result<JobFile> parseJobFile(std::string_view text, const std::filesystem::path &source);

// "scene" when the job renders each object with its own method.
std::string shadingName(JobShading shading);

// The pattern with its placeholders filled in (not yet resolved against a folder).
std::string expandOutput(const BatchJob &job, JobShading shading, std::uint32_t frame);

// One output file: the unit of work, of sharding and of --resume.
struct WorkItem {
  std::uint32_t job = 0; // index into JobFile::jobs
  JobShading shading;
  std::uint32_t frame = 0;
  std::filesystem::path output; // resolved against the output root
};

// Every work item of the file in a fixed order: by job, then shading (as listed), then frame.
// `outputRoot` is where relative outputs go (empty: the job file's folder). Fails when two items
// would write the same file.
Result<std::vector<WorkItem>> workItems(const JobFile &file,
                                        const std::filesystem::path &outputRoot = {});

// Shard I of N (I counts from 0, like Kubernetes' JOB_COMPLETION_INDEX).
struct Shard {
  std::uint32_t index = 0;
  std::uint32_t count = 1;
};
Result<Shard> parseShard(std::string_view text); // "I/N"

// Shard I's slice of `total` items: the contiguous range [begin, end) with
// begin = ⌊I·total/N⌋, end = ⌊(I+1)·total/N⌋. The N slices are disjoint, cover every item, differ
// in size by at most one, and keep a job's frames together (each shard loads few scenes).
struct ItemRange {
  std::size_t begin = 0, end = 0;
};
ItemRange shardRange(std::size_t total, Shard shard);

} // namespace sl
