#pragma once
// What a batch says when it ends (docs/batch.md#summary): a few lines for a person on standard
// output, and where the full JSON summary goes by default. The JSON itself is batchSummaryJson
// (batch_runner.h).
#include <filesystem>
#include <string>

#include "batch/batch_runner.h"
#include "batch/job_file.h"

namespace sl {

// The summary's default file: `summary.json` in `outputFolder` for an unsharded batch (N = 1),
// `summary-shard-I-of-N.json` for shard I of N, so that the shards of one batch writing into one
// folder never overwrite each other's.
std::filesystem::path defaultSummaryPath(const std::filesystem::path &outputFolder, Shard shard);

// The lines printed on standard output at the end, e.g.
//   batch: failed: jobs.json, shard 2/4
//   jobs:    2 ok, 1 failed (of 3)
//   frames:  36 written, 5 already complete, 1 not written (of 42)
//   time:    1.2 s, 34.2 frames/s after the first frame (0.17 s)
//   summary: results/summary-shard-2-of-4.json
// When the shard had nothing left to render, the frames line says "nothing to do" and why, and
// there is no time line. `summaryPath` is where the JSON went (empty: it was not written).
std::string batchOutcomeText(const JobFile &file, const BatchReport &report,
                             const std::filesystem::path &summaryPath);

} // namespace sl
