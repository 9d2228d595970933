// `shadelab check` end to end: one short line per scene and pipeline, then "N passed, M failed";
// --verbose adds the details; --json prints one document whose values are the lines'; exit 1
// when a check fails. The scenes are two hard cases (tests/hard/, 64×64 and 96×96):
// light_behind.json is exactly 0 everywhere (ks = 1, kd = ka = 0, the light behind every
// surface); renormalisation.json fails only under Phong with --naive 2 (kNaiveNoRenormalize,
// shaders/include/controls/negative_controls.h: Phong's interpolated normal is not renormalised;
// flat and Gouraud never interpolate a normal per fragment).
#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "json_keys.h"
#include "run_command.h"

namespace sl {
namespace {

using CliRun = test::CommandResult;

std::string hard(const std::string &file) {
  return std::string(SHADELAB_SOURCE_DIR) + "/tests/hard/" + file;
}

// Standard output only (stderr dropped), with validation on.
CliRun checkStdout(const std::string &args) {
  return test::runCommand("SHADELAB_VALIDATION=1 " SHADELAB_EXE " " + args + " 2>/dev/null");
}

std::vector<std::string> lines(const std::string &text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

const std::string kMixed =
    "check --naive 2 " + hard("light_behind.json") + " " + hard("renormalisation.json");

// A pipeline's line: "PATH METHOD PASS|FAIL  max err E (A of B above T)[ -- reasons]".
const std::regex kLine(R"((\S+) (flat|gouraud|phong) +(PASS|FAIL)  max err (\S+) \((\d+) of )"
                       R"((\d+) above (\S+)\)( -- .+)?)");

TEST(CheckCli, PrintsOneShortLinePerSceneAndPipelineThenTheCounts) {
  const CliRun r = checkStdout(kMixed);
  EXPECT_EQ(r.status, 1) << r.output;
  const std::vector<std::string> out = lines(r.output);
  ASSERT_EQ(out.size(), 7u) << r.output;
  const char *methods[] = {"flat", "gouraud", "phong"};
  for (std::size_t i = 0; i < 6; ++i) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(out[i], m, kLine)) << out[i];
    EXPECT_EQ(m[1], hard(i < 3 ? "light_behind.json" : "renormalisation.json")) << out[i];
    EXPECT_EQ(m[2], methods[i % 3]) << out[i];
    const bool fails = i == 5; // renormalisation.json under Phong
    EXPECT_EQ(m[3], fails ? "FAIL" : "PASS") << out[i];
    EXPECT_EQ(m[8].matched, fails) << "the reasons follow a failure only: " << out[i];
    // Short: the path, then at most this much (the reasons of a failure included); the lines
    // were ~300 characters.
    EXPECT_LE(out[i].size() - m[1].length(), 100u) << out[i];
  }
  EXPECT_EQ(out[6], "5 passed, 1 failed");

  const CliRun pass = checkStdout("check " + hard("light_behind.json"));
  EXPECT_EQ(pass.status, 0) << pass.output;
  EXPECT_EQ(lines(pass.output).size(), 4u) << pass.output;
  EXPECT_EQ(lines(pass.output).back(), "3 passed, 0 failed") << pass.output;
}

TEST(CheckCli, VerboseAddsTheDetailsBelowEachLine) {
  const CliRun r = checkStdout("check -v " + hard("light_behind.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> out = lines(r.output);
  ASSERT_EQ(out.size(), 7u) << r.output;
  for (std::size_t i = 1; i < 6; i += 2) {
    // Every value is exactly 0 here, so none is NaN, Inf, negative or over the bound.
    EXPECT_EQ(out[i].rfind("  nan 0 inf 0 neg 0 over-bound 0 (max 0, bound (", 0), 0u) << out[i];
    EXPECT_NE(out[i].find(" masked (0 in the shadow band), coverage diff 0; worst ("),
              std::string::npos)
        << out[i];
  }
}

// The text line's numbers, from the JSON object of the same pipeline.
std::string lineFromJson(const nlohmann::json &m) {
  return fmt::format("{} ({} of {} above {:.2g})",
                     fmt::format("{:.3g}", m["max_error"].get<float>()),
                     m["above_tolerance"].get<std::size_t>(),
                     m["compared_pixels"].get<std::size_t>(), m["tolerance"].get<float>());
}

TEST(CheckCli, JsonHoldsEveryFieldAndAgreesWithTheLines) {
  const CliRun text = checkStdout(kMixed);
  const CliRun json = checkStdout(kMixed + " --json");
  EXPECT_EQ(json.status, 1) << json.output;
  const nlohmann::json doc = nlohmann::json::parse(json.output, nullptr, false);
  ASSERT_TRUE(doc.is_object()) << "stdout is one JSON document:\n" << json.output;
  EXPECT_EQ(test::keysNotSnakeCase(doc), std::vector<std::string>{});
  EXPECT_EQ(doc["passed"], false);
  EXPECT_EQ(doc["summary"]["passed"], 5);
  EXPECT_EQ(doc["summary"]["failed"], 1);
  ASSERT_EQ(doc["scenes"].size(), 2u) << json.output;

  const std::vector<std::string> out = lines(text.output);
  ASSERT_EQ(out.size(), 7u) << text.output;
  const char *fields[] = {"method",
                          "passed",
                          "failures",
                          "known_issue",
                          "nan",
                          "inf",
                          "negative",
                          "above_bound",
                          "bound",
                          "max_value",
                          "not_exact",
                          "compared",
                          "not_compared",
                          "tolerance",
                          "compared_pixels",
                          "masked_pixels",
                          "shadow_band_pixels",
                          "coverage_diff",
                          "above_tolerance",
                          "max_error",
                          "p999_error",
                          "raw_max_error",
                          "worst"};
  for (std::size_t s = 0; s < 2; ++s) {
    const nlohmann::json &scene = doc["scenes"][s];
    EXPECT_EQ(scene["scene"], hard(s == 0 ? "light_behind.json" : "renormalisation.json"));
    EXPECT_EQ(scene["passed"], s == 0);
    ASSERT_EQ(scene["methods"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      const nlohmann::json &m = scene["methods"][k];
      const std::string &line = out[3 * s + k];
      for (const char *f : fields) EXPECT_TRUE(m.contains(f)) << f << " in " << m.dump();
      EXPECT_NE(line.find(fmt::format(" {:<7} {}  max err {}", m["method"].get<std::string>(),
                                      m["passed"] == true ? "PASS" : "FAIL", lineFromJson(m))),
                std::string::npos)
          << line << "\nvs " << m.dump();
      EXPECT_EQ(m["failures"].empty(), m["passed"] == true) << m.dump();
      for (const nlohmann::json &reason : m["failures"])
        EXPECT_NE(line.find(reason.get<std::string>()), std::string::npos) << line;
      ASSERT_TRUE(m["worst"].is_object()) << m.dump();
      EXPECT_LT(m["worst"]["pixel"][0].get<unsigned>(), s == 0 ? 64u : 96u) << m.dump();
      EXPECT_EQ(m["worst"]["gpu"].size(), 3u);
      if (s == 0) { // exactly 0 everywhere: the values, not just the verdict
        EXPECT_EQ(m["max_value"], 0.0) << m.dump();
        EXPECT_EQ(m["max_error"], 0.0) << m.dump();
        EXPECT_EQ(m["not_exact"], 0) << m.dump();
        EXPECT_EQ(m["nan"], 0);
      } else {
        EXPECT_TRUE(m["not_exact"].is_null()) << "no exact value in renormalisation.json";
      }
    }
  }
  const nlohmann::json &phong = doc["scenes"][1]["methods"][2];
  EXPECT_EQ(phong["passed"], false);
  EXPECT_GT(phong["above_tolerance"].get<std::size_t>(),
            phong["compared_pixels"].get<std::size_t>() / 2)
      << "an unrenormalised normal is wrong over most of an 8-segment sphere";
}

} // namespace
} // namespace sl
