// CMakePresets.json (README "Install"): CMake itself reads the file and lists every preset the
// README names; configuring each one gives the folder and cache values the README promises, and
// the deb workflow configures, builds and packages the release preset.
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace fs = std::filesystem;

namespace {

std::string cacheValue(const fs::path &buildDir, const std::string &name) {
  std::ifstream in(buildDir / "CMakeCache.txt");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(name + ":", 0) == 0) return line.substr(line.find('=') + 1);
  return "(not set)";
}

// The names `cmake --list-presets=all` lists under "Available KIND presets:".
std::string listedSection(const std::string &listing, const std::string &kind) {
  const auto from = listing.find("Available " + kind + " presets:");
  if (from == std::string::npos) return "";
  return listing.substr(from, listing.find("Available ", from + 1) - from);
}

TEST(Presets, CMakeListsEveryPreset) {
  const sl::test::CommandResult r = sl::test::runCommand(
      "cd " SHADELAB_SOURCE_DIR " && " SHADELAB_CMAKE " --list-presets=all 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char *kind : {"configure", "build", "test"})
    for (const char *name : {"release", "debug", "sanitize"})
      EXPECT_NE(listedSection(r.output, kind).find(std::string("\"") + name + "\""),
                std::string::npos)
          << kind << " preset " << name << ":\n"
          << r.output;
  for (const char *kind : {"package", "workflow"})
    EXPECT_NE(listedSection(r.output, kind).find("\"deb\""), std::string::npos) << r.output;
}

struct PresetCase {
  const char *preset;
  const char *binaryDir; // as the README names it
  const char *buildType;
  const char *sanitize; // SHADELAB_SANITIZE in the cache ("(not set)": the option's default, OFF)
};

void PrintTo(const PresetCase &c, std::ostream *os) { *os << c.preset; }

class ConfiguredPreset : public testing::TestWithParam<PresetCase> {};

// The presets run in a copy of CMakePresets.json beside a project that declares no language and
// installs one file, so that CMake resolves each preset (inheritance, macros, binaryDir, cache
// variables, the workflow's steps) in a fraction of a second instead of building all of shadelab.
fs::path presetProbe(const std::string &name) {
  const fs::path probe = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "presets" / name;
  fs::remove_all(probe);
  fs::create_directories(probe);
  fs::copy_file(SHADELAB_SOURCE_DIR "/CMakePresets.json", probe / "CMakePresets.json");
  std::ofstream(probe / "CMakeLists.txt")
      << "cmake_minimum_required(VERSION 3.25)\n"
         "project(presets_probe VERSION 1.2.3 LANGUAGES NONE)\n"
         "file(WRITE ${CMAKE_BINARY_DIR}/probe.txt probe)\n"
         "install(FILES ${CMAKE_BINARY_DIR}/probe.txt DESTINATION share/probe)\n"
         "set(CPACK_PACKAGE_CONTACT probe)\n"
         "include(CPack)\n";
  return probe;
}

TEST_P(ConfiguredPreset, WritesItsBuildTypeAndOptionsToItsFolder) {
  const PresetCase &c = GetParam();
  const fs::path probe = presetProbe(c.preset);
  const sl::test::CommandResult r = sl::test::runCommand(
      "cd '" + probe.string() + "' && " + SHADELAB_CMAKE " --preset " + c.preset + " 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path dir = probe / c.binaryDir;
  ASSERT_TRUE(fs::exists(dir / "CMakeCache.txt")) << r.output;
  EXPECT_EQ(cacheValue(dir, "CMAKE_BUILD_TYPE"), c.buildType);
  EXPECT_EQ(cacheValue(dir, "SHADELAB_SANITIZE"), c.sanitize);
  EXPECT_EQ(cacheValue(dir, "CMAKE_GENERATOR"), "Ninja");
}

INSTANTIATE_TEST_SUITE_P(
    Presets, ConfiguredPreset,
    testing::Values(PresetCase{"release", "build-release", "Release", "(not set)"},
                    PresetCase{"debug", "build-debug", "Debug", "(not set)"},
                    PresetCase{"sanitize", "build-asan", "RelWithDebInfo", "ON"}),
    [](const auto &info) { return std::string(info.param.preset); });

// `cmake --workflow --preset deb`: configure and build the release preset, then package it.
TEST(Presets, WorkflowDebPackagesTheReleaseBuild) {
  const fs::path probe = presetProbe("workflow");
  const sl::test::CommandResult r = sl::test::runCommand(
      "cd '" + probe.string() + "' && " SHADELAB_CMAKE " --workflow --preset deb 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cacheValue(probe / "build-release", "CMAKE_BUILD_TYPE"), "Release");
  const fs::path deb = probe / "build-release/packages/presets_probe-1.2.3-Linux.deb";
  ASSERT_TRUE(fs::exists(deb)) << r.output;
  EXPECT_EQ(sl::test::runCommand("dpkg -c '" + deb.string() +
                                 "' | grep -c ' ./usr/share/probe/probe.txt$'")
                .output,
            "1\n");
}

} // namespace
