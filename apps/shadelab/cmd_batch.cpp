// shadelab batch JOBS.json: many offscreen renders from a job file, sharded across workers by a
// deterministic slice (docs/batch.md).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include <fmt/format.h>
#include <unistd.h>

#include "apps/shadelab/commands.h"
#include "batch/batch_outcome.h"
#include "batch/batch_runner.h"
#include "batch/job_file.h"
#include "core/atomic_file.h"

namespace sl::app {

namespace {

namespace fs = std::filesystem;

struct BatchCommandOptions {
  std::string jobFile;
  std::string out;
  std::string shard;
  unsigned jobs = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  bool resume = false;
  int pngCompression = 1;
  bool failFast = false;
  bool list = false;
  std::string summary;
  std::string progress = "auto";
  std::string assetRoot;
  std::vector<std::string> overrides; // -D
  DisplayOptions display;
  DeviceOptions device;
};

ProgressStyle progressStyle(const std::string &name) {
  if (name == "bar") return ProgressStyle::Bar;
  if (name == "log") return ProgressStyle::Log;
  if (name == "none") return ProgressStyle::None;
  return ProgressStyle::Auto;
}

// Where the JSON summary goes: --summary FILE, "-" for standard output, else one file per shard
// in the output folder (batch_outcome.h). Its folder is created and checked before anything
// renders, so that a batch never renders for an hour and then cannot say what it did.
Result<fs::path> summaryPath(const BatchCommandOptions &o, const JobFile &file, Shard shard) {
  if (o.summary == "-") return fs::path();
  const fs::path path =
      !o.summary.empty()
          ? fs::path(o.summary)
          : defaultSummaryPath(o.out.empty() ? file.directory : fs::path(o.out), shard);
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || ::access(folder.c_str(), W_OK) != 0)
    return Error{fmt::format("{}: cannot write the summary: {}", path.string(),
                             ec ? ec.message() : std::strerror(errno))};
  return path;
}

// The JSON to its file (written beside it and renamed, like the images) or standard output, and
// the few lines for a person on standard output. Returns the exit status.
int reportBatch(const JobFile &file, const BatchReport &report, const fs::path &path) {
  const std::string json = batchSummaryJson(file, report);
  int status = report.exitStatus();
  if (path.empty()) {
    std::fputs(json.c_str(), stdout);
  } else {
    const Result<void> written = writeFileAtomically(path, json);
    if (!written) {
      fail(written.error().message);
      status = std::max(status, 1);
    }
    std::fputs(batchOutcomeText(file, report, written ? path : fs::path()).c_str(), stdout);
  }
  if (!report.error.empty()) fail(report.error);
  return status;
}

int runBatchCommand(const BatchCommandOptions &o) {
  Shard shard;
  if (!o.shard.empty()) { // before the job file: a wrong command line is reported first
    Result<Shard> parsed = parseShard(o.shard);
    if (!parsed) return failUsage("batch: " + parsed.error().message);
    shard = *parsed;
  }
  Result<JobFile> file = loadJobFile(o.jobFile);
  if (!file) return fail(file.error().message);
  Result<std::vector<WorkItem>> items = workItems(*file, o.out);
  if (!items) return fail(items.error().message);
  const ItemRange range = shardRange(items->size(), shard);
  const std::span<const WorkItem> slice(items->data() + range.begin, range.end - range.begin);

  if (o.list) { // what this shard would render (with --resume: what is left to render)
    for (const WorkItem &item : slice)
      if (!o.resume || !isCompleteOutput(item.output)) std::printf("%s\n", item.output.c_str());
    return 0;
  }
  Result<fs::path> summary = summaryPath(o, *file, shard);
  if (!summary) return fail(summary.error().message);
  const BatchOptions options{.encoderThreads = o.jobs,
                             .resume = o.resume,
                             .failFast = o.failFast,
                             .device = contextOptions(o.device),
                             .progress = progressStyle(o.progress),
                             .shard = shard,
                             .assetRoot = o.assetRoot,
                             .overrides = o.overrides,
                             .exposure = exposureOption(o.display),
                             .tonemap = tonemapOption(o.display),
                             .pngCompression = o.pngCompression};
  return reportBatch(*file, runBatch(*file, slice, options), *summary);
}

void defineBatchOptions(CLI::App &cmd, BatchCommandOptions &o) {
  cmd.add_option("jobs_file", o.jobFile, "job file (JSON, docs/batch.md)")->required();
  cmd.add_option("--out", o.out,
                 "folder that relative output patterns resolve against (default: the job "
                 "file's folder)");
  cmd.add_option("--shard", o.shard,
                 "render only slice I of N (I counts from 0: 0/4 … 3/4), e.g. "
                 "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT or $JOB_COMPLETION_INDEX/N");
  cmd.add_option("--jobs", o.jobs,
                 "encoder threads that write images while the next frame renders; 0 encodes "
                 "serially on the render thread (default: the number of CPU threads, at most 8)")
      ->check(CLI::Range(0, 256));
  cmd.add_flag("--resume", o.resume, "skip outputs that already exist and are complete");
  cmd.add_option("--png-compression", o.pngCompression,
                 "deflate level of PNG outputs, 0 (stored, largest) to 9; 1 by default: "
                 "encoding limits a batch on a CPU device (level 6 is ~3.5x slower)")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  cmd.add_flag("--fail-fast", o.failFast,
               "stop at the first failing job (default: report it and go on)");
  cmd.add_option("--summary", o.summary,
                 "write the JSON summary to this file, or with - to standard output instead of "
                 "the short summary (default: summary.json in the output folder; with --shard "
                 "I/N, summary-shard-I-of-N.json)");
  cmd.add_flag("--list", o.list,
               "print the outputs this shard would render (with --resume: those still "
               "missing) and exit");
  cmd.add_option("--progress", o.progress,
                 "auto (a bar on a terminal, else log lines), bar, log or none")
      ->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  addAssetRootOption(cmd, o.assetRoot);
  addOverrideOption(cmd, o.overrides);
  addDisplayOptions(cmd, o.display);
  addDeviceOptions(cmd, o.device);
}

} // namespace

Command batchCommand(CLI::App &cmd) {
  return defineCommand(cmd, defineBatchOptions, runBatchCommand);
}

} // namespace sl::app
