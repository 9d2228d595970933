#include "batch/batch_outcome.h"

#include <csignal>
#include <map>

#include <fmt/format.h>

namespace sl {

namespace fs = std::filesystem;

fs::path defaultSummaryPath(const fs::path &outputFolder, Shard shard) {
  if (shard.count <= 1) return outputFolder / "summary.json";
  return outputFolder / fmt::format("summary-shard-{}-of-{}.json", shard.index, shard.count);
}

namespace {

std::string statusWord(const BatchReport &r) {
  if (r.stopSignal == SIGINT) return "interrupted (SIGINT)";
  if (r.stopSignal == SIGTERM) return "interrupted (SIGTERM)";
  if (r.stopSignal) return fmt::format("interrupted (signal {})", r.stopSignal);
  return r.ok() ? "ok" : "failed";
}

// "2 ok, 1 failed (of 3)": the statuses that occur, in a fixed order.
std::string jobsLine(const BatchReport &r) {
  std::map<JobStatus, std::size_t> counts;
  for (const JobReport &j : r.jobs) ++counts[j.status];
  std::string line;
  for (JobStatus s : {JobStatus::Ok, JobStatus::Failed, JobStatus::Interrupted, JobStatus::NotRun})
    if (counts[s]) line += fmt::format("{}{} {}", line.empty() ? "" : ", ", counts[s], toString(s));
  if (line.empty()) return "none in this shard";
  return line + fmt::format(" (of {})", r.jobs.size());
}

// "failed:  jobs[1] (broken): ERROR" for the first failed jobs.
std::string failedLines(const JobFile &file, const BatchReport &r) {
  std::string lines;
  std::size_t failed = 0;
  for (const JobReport &j : r.jobs) {
    if (j.status != JobStatus::Failed) continue;
    if (++failed <= kMaxFailedJobLines)
      lines += fmt::format("failed:  {}: {}\n", jobTitle(file.jobs.at(j.job)), j.error);
  }
  if (failed > kMaxFailedJobLines)
    lines += fmt::format("failed:  … and {} more failed jobs (see the summary)\n",
                         failed - kMaxFailedJobLines);
  return lines;
}

std::string framesLine(const BatchReport &r) {
  if (r.frames == 0) return "nothing to do: this shard has no work items";
  // Nothing rendered or attempted: every output was complete before the run.
  if (r.resumed == r.frames)
    return fmt::format("nothing to do: all {} outputs were complete already", r.frames);
  std::string line = fmt::format("{} written", r.rendered);
  if (r.resumed) line += fmt::format(", {} already complete", r.resumed);
  if (const std::size_t missing = r.frames - r.rendered - r.resumed)
    line += fmt::format(", {} not written", missing);
  return line + fmt::format(" (of {})", r.frames);
}

std::string timeLine(const BatchReport &r) {
  std::string line = fmt::format("{:.1f} s", r.seconds);
  if (r.framesPerSecond > 0) line += fmt::format(", {:.1f} frames/s", r.framesPerSecond);
  if (r.firstFrameSeconds)
    line += fmt::format(", first frame after {:.2f} s", *r.firstFrameSeconds);
  return line;
}

} // namespace

std::string jobTitle(const BatchJob &job) {
  return job.name.empty() ? job.fieldPath : fmt::format("{} ({})", job.fieldPath, job.name);
}

std::string batchOutcomeText(const JobFile &file, const BatchReport &r,
                             const fs::path &summaryPath) {
  std::string text = fmt::format("batch: {}: {}", statusWord(r), file.path.string());
  if (r.shard.count > 1) text += fmt::format(", shard {}/{}", r.shard.index, r.shard.count);
  text += "\njobs:    " + jobsLine(r) + "\n" + failedLines(file, r);
  text += "frames:  " + framesLine(r) + "\n";
  if (r.resumed < r.frames) text += "time:    " + timeLine(r) + "\n"; // something to do
  text += "summary: " + (summaryPath.empty() ? std::string("not written") : summaryPath.string()) +
          "\n";
  return text;
}

} // namespace sl
