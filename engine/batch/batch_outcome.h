#pragma once
// What a batch says when it ends (docs/batch.md#summary): a few lines for a person on standard
// output, and where the full JSON summary goes by default. The JSON itself is batchSummaryJson
// (batch_runner.h).
#include <filesystem>
#include <string>

#include "batch/batch_runner.h"
#include "batch/job_file.h"

namespace sl {

inline constexpr std::size_t kMaxFailedJobLines = 5; // more: "… and N more failed jobs"

// The summary's default file: `summary.json` in `outputFolder` for an unsharded batch (N = 1),
// `summary-shard-I-of-N.json` for shard I of N, so that the shards of one batch writing into one
// folder never overwrite each other's.
std::filesystem::path defaultSummaryPath(const std::filesystem::path &outputFolder, Shard shard);

// How the progress and the summary name a job: "jobs[1]", or "jobs[1] (hero)" when it has a name.
std::string jobTitle(const BatchJob &job);

// The lines printed on standard output at the end, e.g.
//   batch: failed: jobs.json, shard 2/4
//   jobs:    2 ok, 1 failed (of 3)
//   failed:  jobs[1] (broken): bad.json: lights[0].attenuation: a + b + c must be > 0
//   frames:  36 written, 5 already complete, 1 not written (of 42)
//   time:    1.2 s, 34.2 frames/s, first frame after 0.17 s
//   summary: results/summary-shard-2-of-4.json
// A line per failed job (the first kMaxFailedJobLines of them), so that its error is seen with
// --progress none too. When the shard had nothing left to render, the frames line says "nothing
// to do" and why, and there is no time line. `summaryPath` is where the JSON went (empty: it was
// not written).
std::string batchOutcomeText(const JobFile &file, const BatchReport &report,
                             const std::filesystem::path &summaryPath);

} // namespace sl
