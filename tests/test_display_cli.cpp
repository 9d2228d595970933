// Display transforms end to end (docs/display.md): `--exposure` and `--tonemap` (and the scene's
// and batch jobs' fields) change 8-bit outputs only, as the CPU's copy of the curves says, and
// leave the float formats' linear values and `none` at 0 stops exactly as they were.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "image/image_io.h"
#include "run_command.h"
#include "shading/display.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

// Whether two 8-bit files hold the same pixels (batch and render deflate PNGs at other levels).
bool samePixels(const fs::path &a, const fs::path &b) {
  Result<ImageF> x = readImage(a, true), y = readImage(b, true);
  return x.ok() && y.ok() && x->width == y->width && x->height == y->height &&
         x->pixels == y->pixels;
}

std::string readFile(const fs::path &path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class DisplayCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir =
        fs::path(SHADELAB_TEST_OUTPUT_DIR) /
        ("display_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  // `shadelab COMMAND SCENE --size 96x72 ARGS -o DIR/NAME`, which must succeed.
  fs::path run(const std::string &command, const std::string &name, const std::string &args = "") {
    const fs::path out = dir / name;
    const test::CommandResult r =
        test::runShadelab(command + " " + scene + " --size 96x72 " + args + " -o " + out.string());
    EXPECT_EQ(r.status, 0) << r.output;
    return out;
  }
  std::string scene = std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/shadows.json";
  fs::path dir;
};

// Each float pixel bit for bit: EXR (RGBA), PFM and HDR (RGB) ignore the display transform.
TEST_F(DisplayCli, FloatOutputsKeepTheLinearValues) {
  for (const char *ext : {".exr", ".pfm", ".hdr"}) {
    const fs::path plain = run("render", std::string("plain") + ext);
    const fs::path mapped =
        run("render", std::string("mapped") + ext, "--tonemap aces --exposure 2");
    Result<ImageF> a = readImage(plain), b = readImage(mapped);
    ASSERT_TRUE(a.ok() && b.ok()) << ext;
    ASSERT_EQ(a->pixels.size(), b->pixels.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a->pixels.size(); ++i) differing += a->pixels[i] != b->pixels[i];
    EXPECT_EQ(differing, 0u) << ext;
    if (std::string(ext) == ".pfm") {
      EXPECT_TRUE(readFile(plain) == readFile(mapped));
    }
  }
}

// `none` at 0 stops compiles no transform in: the same bytes as a render without the options.
TEST_F(DisplayCli, NoneAtZeroStopsIsTheUnchangedImage) {
  const fs::path plain = run("render", "plain.png");
  const fs::path none = run("render", "none.png", "--tonemap none --exposure 0");
  EXPECT_TRUE(readFile(plain) == readFile(none));
  const fs::path brighter = run("render", "brighter.png", "--exposure 1");
  EXPECT_FALSE(readFile(plain) == readFile(brighter)) << "--exposure 1 changed nothing";
}

// The GPU's 8-bit pixels against the CPU's copy of the curves applied to the same render's linear
// EXR, then the exact sRGB curve rounded to 8 bits: the shaders' float maths and the target's
// sRGB store against the CPU's. Measured on lavapipe: at most 1 step, on a few pixels (the
// rounding of values at a step's midpoint); tolerance 1 step.
TEST_F(DisplayCli, EightBitOutputsAreTheCurveOfTheLinearImage) {
  const fs::path linear = run("render", "linear.exr");
  Result<ImageF> exr = readImage(linear);
  ASSERT_TRUE(exr.ok()) << exr.error().message;
  for (const char *tonemap : {"none", "reinhard", "aces", "neutral"}) {
    const fs::path png = run("render", std::string(tonemap) + ".png",
                             std::string("--exposure 1.5 --tonemap ") + tonemap);
    Result<ImageF> bytes = readImage(png, true); // b/255, not decoded
    ASSERT_TRUE(bytes.ok()) << bytes.error().message;
    ASSERT_EQ(bytes->pixels.size(), exr->pixels.size());
    Output o;
    o.exposure = 1.5f;
    o.tonemap = *parseTonemap(tonemap);
    int worst = 0;
    std::size_t off = 0;
    for (std::size_t i = 0; i < exr->pixels.size(); ++i) {
      const glm::vec3 shown = displayedColor(o, glm::vec3(exr->pixels[i]));
      for (int c = 0; c < 3; ++c) {
        const long expected = std::lround(linearToSrgb(shown[c]) * 255.0f);
        const long actual = std::lround(bytes->pixels[i][c] * 255.0f);
        worst = std::max(worst, int(std::abs(actual - expected)));
        off += actual != expected;
      }
    }
    std::printf("%s: %zu of %zu channels one step off, worst %d\n", tonemap, off,
                exr->pixels.size() * 3, worst);
    EXPECT_LE(worst, 1) << tonemap;
  }
}

// The CPU reference's 8-bit output runs the same C++ copy of the curve: exactly the EXR's values
// through displayedColor and the 8-bit writer.
TEST_F(DisplayCli, ReferenceAppliesTheCurveOnTheCpu) {
  scene = std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/lecture_example.json";
  const fs::path linear = run("reference", "linear.exr");
  const fs::path png = run("reference", "neutral.png", "--tonemap neutral --exposure 2");
  Result<ImageF> exr = readImage(linear), bytes = readImage(png, true);
  ASSERT_TRUE(exr.ok() && bytes.ok());
  Output o;
  o.exposure = 2.0f;
  o.tonemap = Tonemap::Neutral;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < exr->pixels.size(); ++i) {
    const glm::vec3 shown = displayedColor(o, glm::vec3(exr->pixels[i]));
    for (int c = 0; c < 3; ++c)
      differing +=
          std::lround(linearToSrgb(shown[c]) * 255.0f) != std::lround(bytes->pixels[i][c] * 255.0f);
  }
  EXPECT_EQ(differing, 0u);
}

// A job's "exposure" and "tonemap" are `render --exposure --tonemap`, pixel for pixel; batch's
// own options replace every job's.
TEST_F(DisplayCli, BatchJobFieldsAndOptionsEqualRender) {
  const fs::path expected = run("render", "render.png", "--tonemap reinhard --exposure -0.5");
  const fs::path jobs = dir / "jobs.json";
  std::ofstream(jobs) << R"({"jobs": [{"scene": ")" << scene
                      << R"(", "size": [96, 72], "output": "job.png", "tonemap": "reinhard",)"
                      << R"( "exposure": -0.5}]})";
  test::CommandResult r = test::runShadelab("batch " + jobs.string() + " --progress none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(samePixels(dir / "job.png", expected));
  const fs::path aces = run("render", "aces.png", "--tonemap aces");
  fs::remove(dir / "job.png");
  r = test::runShadelab("batch " + jobs.string() + " --progress none --tonemap aces --exposure 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(samePixels(dir / "job.png", aces));
}

TEST_F(DisplayCli, BadValuesAreUsageErrorsNamingTheOption) {
  test::CommandResult r = test::runShadelab("render " + scene + " --tonemap acse -o x.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--tonemap: unknown tonemap 'acse'; did you mean 'aces'?"),
            std::string::npos)
      << r.output;
  r = test::runShadelab("render " + scene + " --exposure 17 -o x.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--exposure: expected a number of stops in [-16, 16], got '17'"),
            std::string::npos)
      << r.output;
  r = test::runShadelab("render " + scene + " --exposure nan -o x.png");
  EXPECT_EQ(r.status, 2) << r.output;
}

} // namespace
} // namespace sl
