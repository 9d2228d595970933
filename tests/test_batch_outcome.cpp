// What `shadelab batch` says when it ends (docs/batch.md#summary): a few lines on stdout, the JSON
// summary in one file per shard in the output folder (or --summary FILE, or - for stdout), and
// "nothing to do" instead of an empty progress line when every output is complete.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "batch/batch_outcome.h"

#include "run_command.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

TEST(BatchOutcome, TheDefaultSummaryIsNamedByShard) {
  EXPECT_EQ(defaultSummaryPath("results", {}), fs::path("results/summary.json"));
  EXPECT_EQ(defaultSummaryPath("results", {0, 1}), fs::path("results/summary.json"));
  EXPECT_EQ(defaultSummaryPath("results", {2, 4}), fs::path("results/summary-shard-2-of-4.json"));
  EXPECT_EQ(defaultSummaryPath("", {0, 16}), fs::path("summary-shard-0-of-16.json"));
}

JobReport jobReport(std::uint32_t job, JobStatus status, std::uint32_t frames,
                    std::uint32_t rendered, std::uint32_t resumed, std::string error = "") {
  return {.job = job,
          .status = status,
          .frames = frames,
          .rendered = rendered,
          .resumed = resumed,
          .error = std::move(error)};
}

// A job file of `n` jobs, the second named "broken".
JobFile jobFile(std::size_t n) {
  JobFile file;
  file.path = "jobs.json";
  for (std::size_t i = 0; i < n; ++i)
    file.jobs.push_back({.name = i == 1 ? "broken" : "", .fieldPath = fmt::format("jobs[{}]", i)});
  return file;
}

TEST(BatchOutcome, TheLinesCountJobsAndFramesAndSayWhyAJobFailed) {
  const JobFile file = jobFile(3);
  BatchReport r;
  r.shard = {2, 4};
  r.jobs = {jobReport(0, JobStatus::Ok, 30, 25, 5),
            jobReport(1, JobStatus::Failed, 1, 0, 0, "bad.json: cannot open"),
            jobReport(2, JobStatus::Ok, 11, 11, 0)};
  r.frames = 42;
  r.rendered = 36;
  r.resumed = 5;
  r.seconds = 1.23;
  r.framesPerSecond = 34.25;
  r.firstFrameSeconds = 0.171;
  EXPECT_EQ(batchOutcomeText(file, r, "results/summary-shard-2-of-4.json"),
            "batch: failed: jobs.json, shard 2/4\n"
            "jobs:    2 ok, 1 failed (of 3)\n"
            "failed:  jobs[1] (broken): bad.json: cannot open\n"
            "frames:  36 written, 5 already complete, 1 not written (of 42)\n"
            "time:    1.2 s, 34.2 frames/s, first frame after 0.17 s\n"
            "summary: results/summary-shard-2-of-4.json\n");

  r.stopSignal = 2; // SIGINT
  EXPECT_EQ(batchOutcomeText(file, r, "").substr(0, 40),
            "batch: interrupted (SIGINT): jobs.json, ");
  EXPECT_NE(batchOutcomeText(file, r, "").find("\nsummary: not written\n"), std::string::npos);
}

TEST(BatchOutcome, AtMostFiveFailedJobsAreListed) {
  const JobFile file = jobFile(7);
  BatchReport r;
  for (std::uint32_t j = 0; j < 7; ++j)
    r.jobs.push_back(jobReport(j, JobStatus::Failed, 1, 0, 0, fmt::format("error {}", j)));
  r.frames = 7;
  const std::string text = batchOutcomeText(file, r, "s.json");
  EXPECT_NE(text.find("failed:  jobs[0]: error 0\nfailed:  jobs[1] (broken): error 1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("failed:  jobs[4]: error 4\nfailed:  … and 2 more failed jobs (see the "
                      "summary)\nframes:  0 written, 7 not written (of 7)\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("error 5"), std::string::npos) << text;
}

TEST(BatchOutcome, NothingLeftToRenderSaysSo) {
  const JobFile file = jobFile(1);
  BatchReport done;
  done.jobs = {jobReport(0, JobStatus::Ok, 7, 0, 7)};
  done.frames = done.resumed = 7;
  EXPECT_EQ(batchOutcomeText(file, done, "summary.json"),
            "batch: ok: jobs.json\n"
            "jobs:    1 ok (of 1)\n"
            "frames:  nothing to do: all 7 outputs were complete already\n"
            "summary: summary.json\n");
  BatchReport empty;
  empty.shard = {0, 5};
  EXPECT_EQ(batchOutcomeText(file, empty, "s.json"),
            "batch: ok: jobs.json, shard 0/5\n"
            "jobs:    none in this shard\n"
            "frames:  nothing to do: this shard has no work items\n"
            "summary: s.json\n");
}

// ---- the executable ----------------------------------------------------------------------------

class BatchOutcomeCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) /
          ("batch_outcome_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Three 32x24 frames of one turntable.
    std::ofstream(dir / "jobs.json") << R"({"jobs": [{"scene": ")" SHADELAB_SOURCE_DIR
                                        R"(/data/scenes/default.json", "size": [32, 24],
        "output": "f_{frame}.png", "turntable": {"frames": 3}}]})";
  }
  // `shadelab batch jobs.json ARGS` in `dir`: stdout only, or stderr only.
  test::CommandResult batch(const std::string &args) const {
    return test::runCommand("cd " + dir.string() +
                            " && SHADELAB_VALIDATION=1 " SHADELAB_EXE " batch jobs.json " + args +
                            " 2>/dev/null");
  }
  test::CommandResult batchStderr(const std::string &args) const {
    return test::runCommand("cd " + dir.string() +
                            " && SHADELAB_VALIDATION=1 " SHADELAB_EXE " batch jobs.json " + args +
                            " 2>&1 >/dev/null");
  }
  Json summary(const fs::path &path) const {
    std::ifstream in(dir / path);
    return Json::parse(in, nullptr, false);
  }
  std::set<std::string> files(const fs::path &folder) const {
    std::set<std::string> out;
    for (const auto &e : fs::directory_iterator(dir / folder)) out.insert(e.path().filename());
    return out;
  }
  fs::path dir;
};

TEST_F(BatchOutcomeCli, StdoutIsShortAndTheJsonGoesBesideTheOutputs) {
  test::CommandResult r = batch("--progress none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("batch: ok: jobs.json\njobs:    1 ok (of 1)\n"
                           "frames:  3 written (of 3)\ntime:    ",
                           0),
            0u)
      << r.output;
  EXPECT_NE(r.output.find("\nsummary: summary.json\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('{'), std::string::npos) << "no JSON on stdout:\n" << r.output;
  const Json s = summary("summary.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["rendered"], 3);

  // --summary -: the JSON on stdout instead (for jq), and no file. (--resume: no device needed.)
  fs::remove(dir / "summary.json");
  r = batch("--progress none --resume --summary -");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json piped = Json::parse(r.output, nullptr, false);
  ASSERT_TRUE(piped.is_object()) << r.output;
  EXPECT_EQ(piped["frames"], 3);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST_F(BatchOutcomeCli, ShardsWritingIntoOneFolderKeepTheirOwnSummaries) {
  for (int i = 0; i < 2; ++i) {
    const test::CommandResult r =
        batch("--progress none --out results --shard " + std::to_string(i) + "/2");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("summary: results/summary-shard-" + std::to_string(i) + "-of-2.json\n"),
              std::string::npos)
        << r.output;
  }
  EXPECT_EQ(files("results"),
            (std::set<std::string>{"f_0.png", "f_1.png", "f_2.png", "summary-shard-0-of-2.json",
                                   "summary-shard-1-of-2.json"}));
  // shardRange: ⌊I·3/2⌋ .. ⌊(I+1)·3/2⌋, so shard 0 has one frame and shard 1 two.
  const Json s0 = summary("results/summary-shard-0-of-2.json");
  const Json s1 = summary("results/summary-shard-1-of-2.json");
  ASSERT_TRUE(s0.is_object() && s1.is_object());
  EXPECT_EQ(s0["shard"], Json({{"index", 0}, {"count", 2}}));
  EXPECT_EQ(s0["rendered"], 1);
  EXPECT_EQ(s1["shard"], Json({{"index", 1}, {"count", 2}}));
  EXPECT_EQ(s1["rendered"], 2);
}

TEST_F(BatchOutcomeCli, NothingLeftToRenderSaysNothingToDoAndShowsNoProgress) {
  ASSERT_EQ(batch("--progress none").status, 0);
  for (const char *style : {"log", "bar"}) {
    SCOPED_TRACE(style);
    const std::string args = std::string("--resume --progress ") + style;
    const test::CommandResult err = batchStderr(args);
    ASSERT_EQ(err.status, 0) << err.output;
    EXPECT_EQ(err.output, "batch: nothing to do: the 3 outputs of shard 0/1 are complete\n");
    const test::CommandResult out = batch(args);
    EXPECT_NE(out.output.find("frames:  nothing to do: all 3 outputs were complete already\n"),
              std::string::npos)
        << out.output;
  }
  // A shard with no items: 3 items in 5 shards leave shard 0 empty.
  const test::CommandResult err = batchStderr("--progress bar --shard 0/5 --out empty");
  ASSERT_EQ(err.status, 0) << err.output;
  EXPECT_EQ(err.output, "batch: nothing to do: shard 0/5 has no work items\n");
  EXPECT_TRUE(summary("empty/summary-shard-0-of-5.json").is_object());
}

TEST_F(BatchOutcomeCli, ASummaryThatCannotBeWrittenFailsBeforeAnythingRenders) {
  const test::CommandResult r = batchStderr("--progress none --summary /proc/no/summary.json");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(r.output.rfind("shadelab: error: /proc/no/summary.json: cannot write the summary: ", 0),
            0u)
      << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line:\n" << r.output;
  EXPECT_FALSE(fs::exists(dir / "f_0.png")) << "it rendered before failing";
}

} // namespace
} // namespace sl
