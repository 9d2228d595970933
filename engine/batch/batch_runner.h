#pragma once
// Runs a batch (docs/batch.md): the work items of one shard, in order, on one device.
//
// The device, the renderer (and so every pipeline variant) are created once, on the first frame
// to render; each job's scene is loaded, overridden and uploaded once and reused for all its
// shading methods and frames, and by the next job when its scene equals this one in all that the
// upload holds (render/scene_reuse.h). The render thread renders a frame, copies the read-back
// pixels to host memory and hands them to a pool of encoder threads, then renders the next frame
// while they encode and write; the pool's queue is bounded, so frames in flight (and memory) stay
// bounded over any batch length.
//
// Every file is written to a temporary name and renamed when complete (image_io.h). A job that
// fails (its scene does not load, an override is wrong, a write fails) is reported and the batch
// goes on, unless failFast. SIGINT and SIGTERM stop the batch after the frames in flight have
// been written; a second signal ends the process at once (it may leave temporary files, never a
// partial file under an output's name).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "batch/batch_progress.h"
#include "batch/job_file.h"
#include "gpu/context.h"
#include "image/provenance.h"

namespace sl {

struct BatchOptions {
  unsigned encoderThreads = 2; // 0: encode and write on the render thread, serially
  bool resume = false;         // skip items whose output is complete (isCompleteOutput)
  bool failFast = false;       // stop at the first failing job
  ContextOptions device;
  ProgressStyle progress = ProgressStyle::Auto;
  bool handleSignals = true;          // SIGINT/SIGTERM stop the batch cleanly
  Shard shard;                        // for the report only: the caller chose the items
  std::filesystem::path assetRoot;    // --asset-root: replaces every job's "asset_root"
  std::vector<std::string> overrides; // -D PATH=VALUE: applied to every job's scene after the
                                      // job's own overrides (job_scene.h)
  std::optional<float> exposure;      // --exposure: replaces every job's and scene's (stops)
  std::optional<Tonemap> tonemap;     // --tonemap: likewise
  int pngCompression = 1; // zlib level of PNG outputs (0–9; −1: OpenImageIO's default, 6):
                          // encoding, not rendering, limits a batch on a CPU device
};

enum class JobStatus { Ok, Failed, Interrupted, NotRun };
const char *toString(JobStatus status); // "ok", "failed", "interrupted", "not_run"

struct JobReport {
  std::uint32_t job = 0; // index into JobFile::jobs
  JobStatus status = JobStatus::NotRun;
  double seconds = 0;               // from its start to its last file written
  std::uint32_t frames = 0;         // its work items in this batch
  std::uint32_t rendered = 0;       // files written by this run
  std::uint32_t resumed = 0;        // skipped: already complete (--resume)
  std::vector<std::string> outputs; // its complete outputs, in work-item order
  std::string error;                // the first error; empty when none
  // What its outputs record (image/provenance.h) but the camera, which each frame adds; empty
  // until the job's scene is ready to render.
  Provenance provenance;
};

struct BatchReport {
  std::vector<JobReport> jobs; // the jobs with work items in this batch, in order
  Shard shard;
  std::size_t frames = 0, rendered = 0, resumed = 0;
  double seconds = 0;                      // the whole run
  std::optional<double> firstFrameSeconds; // from the start to the first file written
  double framesPerSecond = 0;        // steady state: files after the first, over the time from the
                                     // first file written to the last (start-up excluded)
  double peakMemoryMiB = 0;          // getrusage: the process's peak resident set
  std::size_t pipelinesCreated = 0;  // pipeline variants the renderer created, in all
  std::size_t pipelineCacheHits = 0; // ... of which the on-disk pipeline cache provided
  std::size_t sceneUploads = 0;      // jobs whose scene was uploaded
  std::size_t sceneReuses = 0;       // jobs that reused the previous job's upload
  int stopSignal = 0;                // SIGINT or SIGTERM if one stopped the batch
  std::string error;                 // a failure of the batch as a whole (no device)

  bool ok() const; // every job ok and no batch error
  // 0 when ok, 128 + signal when a signal stopped the batch, else 1.
  int exitStatus() const;
};

// Renders `items` (a slice of workItems(file), in its order).
BatchReport runBatch(const JobFile &file, std::span<const WorkItem> items,
                     const BatchOptions &options);

// --resume's test: a regular, non-empty file that OpenImageIO opens as an image. Outputs are only
// ever renamed into place when complete, so a file under an output's name is one this test passes.
bool isCompleteOutput(const std::filesystem::path &path);

// The report as JSON (docs/batch.md#summary).
std::string batchSummaryJson(const JobFile &file, const BatchReport &report);

} // namespace sl
