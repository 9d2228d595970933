// -D PATH=VALUE on every command that reads scenes (docs/scene-format.md "Overrides"): a render
// with -D is the render of the same edit written into the file, bit for bit; every command passes
// its -D to the loader (its messages) and refuses a bad one as a usage error; in a batch the
// command line's -D applies after each job's own overrides and wins.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch/job_file.h"
#include "batch/job_scene.h"
#include "image/image_io.h"

#include "run_command.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

// Small enough for every command on lavapipe: 24 × 16 pixels, one sphere, an ambient and a point
// light, material "m".
constexpr std::string_view kScene = R"({
  "camera": {"position": [0, 0.5, 4], "target": [0, 0, 0], "fov_y": 40},
  "output": {"width": 24, "height": 16},
  "lights": [{"type": "ambient", "ambient": [0.1, 0.1, 0.1]},
             {"type": "point", "position": [2, 3, 4], "diffuse": [1, 1, 1], "specular": [1, 1, 1]}],
  "materials": {"m": {"diffuse": [0.6, 0.5, 0.4], "specular": [0.5, 0.5, 0.5], "shininess": 16}},
  "objects": [{"material": "m", "mesh": {"type": "sphere", "radius": 1, "segments": 16, "rings": 8}}]
})";

std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

class Overrides : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) /
          ("overrides_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    write("s.json", std::string(kScene));
  }
  void write(const std::string &name, const std::string &text) const {
    std::ofstream(dir / name) << text;
  }
  std::string path(const std::string &name) const { return (dir / name).string(); }
  // The pixels of an EXR the command wrote (empty when it wrote none).
  std::vector<glm::vec4> pixels(const std::string &name) const {
    Result<ImageF> img = readImage(dir / name);
    EXPECT_TRUE(img) << img.error().message;
    return img ? img->pixels : std::vector<glm::vec4>{};
  }
  fs::path dir;
};

int lineCount(const std::string &s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST_F(Overrides, RenderWithDIsTheRenderOfTheSameEditInTheFile) {
  write("edited.json",
        replaced(replaced(std::string(kScene), R"("shininess": 16)", R"("shininess": 4)"),
                 R"("diffuse": [1, 1, 1])", R"("diffuse": [1, 0.2, 0])"));
  const test::CommandResult d =
      test::runShadelab("render " + path("s.json") + " -o " + path("d.exr") +
                        " -D materials.m.shininess=4 -D 'lights[1].diffuse=[1, 0.2, 0]'");
  ASSERT_EQ(d.status, 0) << d.output;
  for (const char *name : {"edited", "s"}) {
    const test::CommandResult r = test::runShadelab("render " + path(name + std::string(".json")) +
                                                    " -o " + path(name + std::string(".exr")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(pixels("d.exr"), pixels("edited.exr"));
  EXPECT_NE(pixels("d.exr"), pixels("s.exr")); // the edit shows
}

TEST_F(Overrides, ReferenceAndCheckTakeDAsTheSameEdit) {
  write("edited.json", replaced(std::string(kScene), R"("fov_y": 40)", R"("fov_y": 25)"));
  for (const std::string &args : {path("s.json") + " -D camera.fov_y=25 -o " + path("s.exr"),
                                  path("edited.json") + " -o " + path("edited.exr")}) {
    const test::CommandResult r = test::runShadelab("reference " + args);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(pixels("s.exr"), pixels("edited.exr"));
  // check compares each pipeline with its reference for the scene as changed.
  const test::CommandResult c = test::runShadelab(
      "check " + path("s.json") + " -D 'output.shading=\"flat\"' -D camera.fov_y=25");
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("3 passed, 0 failed"), std::string::npos) << c.output;
}

// Each command hands its -D to the scene loader (the loader's message, naming the -D) and checks
// its syntax while the line is parsed (a usage error, exit 2, before anything is read).
TEST_F(Overrides, EveryCommandThatReadsScenesTakesD) {
  write("jobs.json", R"({"jobs": [{"scene": "s.json", "output": "j.exr"}]})");
  const std::string scene = path("s.json");
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"render", "render " + scene + " -o " + path("r.exr")},
      {"view", "view " + scene + " --frames 1"},
      {"check", "check " + scene},
      {"reference", "reference " + scene + " -o " + path("ref.exr")},
      {"bench", "bench " + scene + " --quick --out " + path("bench")},
      {"batch", "batch " + path("jobs.json") + " --progress none"},
  };
  const std::string loaderError =
      "-D output.samples: " + scene +
      ": output.samples: must be a power of two (1, 2, 4, 8, ...), got 3";
  for (const auto &[name, command] : commands) {
    const test::CommandResult help = test::runShadelab(name + " --help");
    EXPECT_NE(help.output.find("-D PATH=VALUE"), std::string::npos) << name;
    EXPECT_NE(help.output.find("docs/scene-format.md \"Overrides\""), std::string::npos) << name;
    const test::CommandResult rejected = test::runShadelab(command + " -D output.samples=3");
    EXPECT_EQ(rejected.status, 1) << command << ":\n" << rejected.output;
    EXPECT_NE(rejected.output.find(loaderError), std::string::npos) << command << ":\n"
                                                                    << rejected.output;
    const test::CommandResult bad = test::runShadelab(command + " -D 'lights[1.diffuse=1'");
    EXPECT_EQ(bad.status, 2) << command << ":\n" << bad.output;
    EXPECT_EQ(bad.output, "shadelab: error: " + name +
                              ": -D: lights[1.diffuse=1: column 9: expected ']' after the index, "
                              "got '.' (see 'shadelab " +
                              name + " --help')\n")
        << command;
  }
  for (const char *never : {"r.exr", "ref.exr", "j.exr"}) EXPECT_FALSE(fs::exists(dir / never));
}

TEST_F(Overrides, AGltfModelWithDIsRefused) {
  const fs::path box =
      fs::path(SHADELAB_TEST_DATA_DIR) / "gltf/assimp/BoxTextured-glTF-Binary/BoxTextured.glb";
  const test::CommandResult r =
      test::runShadelab("render " + box.string() + " -o " + path("g.png") + " -D camera.fov_y=30");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(box.string() + ": -D applies to scene files, and this is a glTF model"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "g.png"));
}

// What is checked after loading (the device's sample counts) names the -D that set the value, as
// the loader's messages do; in a batch, before the job's "samples", which the -D replaced.
TEST_F(Overrides, ADeviceLimitOnAValueThatDSetNamesTheD) {
  write("jobs.json", R"({"jobs": [{"scene": "s.json", "output": "b.exr", "samples": 1}]})");
  const test::CommandResult r = test::runShadelab("render " + path("s.json") + " -o " +
                                                  path("r.exr") + " -D output.samples=64");
  if (r.status == 0) GTEST_SKIP() << "the device renders 64 samples per pixel";
  const std::string named = "-D output.samples: " + path("s.json") + ": output.samples: 64 samples";
  EXPECT_EQ(r.output.rfind("shadelab: error: " + named, 0), 0) << r.output;
  const test::CommandResult b =
      test::runShadelab("batch " + path("jobs.json") + " --progress none -D output.samples=64");
  EXPECT_EQ(b.status, 1) << b.output;
  // The job's error in the summary, by default beside the job file.
  std::ifstream in(path("summary.json"));
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"error\": \"" + named), std::string::npos) << b.output << summary;
}

// The job's own overrides first (camera, materials, size), then the command line's -D: where
// both set a value, the command line wins; what only the job sets stays.
TEST_F(Overrides, InABatchTheCommandLineWinsOverTheJob) {
  const std::string job = R"({"jobs": [{"scene": "s.json", "output": "b.exr", "size": [20, 12],
    "camera": {"fov_y": 30}, "materials": {"m": {"shininess": 3, "diffuse": [0.2, 0.4, 0.6]}}}]})";
  write("jobs.json", job);
  Result<JobFile> file = parseJobFile(job, dir / "jobs.json");
  ASSERT_TRUE(file) << file.error().message;
  Result<JobScene> js = prepareJobScene(
      *file, file->jobs[0],
      LoadOptions{{}, {"materials.m.shininess=50", "output.width=22", "camera.near=0.5"}});
  ASSERT_TRUE(js) << js.error().message;
  const Scene &scene = js->scene;
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material &m = scene.materials[0];
  EXPECT_EQ(m.name, "m");
  EXPECT_EQ(m.shininess, 50.0f);                     // -D over the job
  EXPECT_EQ(m.diffuse, glm::vec3(0.2f, 0.4f, 0.6f)); // the job's
  EXPECT_EQ(scene.camera.fovYDegrees, 30.0f);        // the job's
  EXPECT_EQ(scene.camera.nearPlane, 0.5f);           // -D's
  EXPECT_EQ(scene.output.width, 22u);                // -D over the job's size
  EXPECT_EQ(scene.output.height, 12u);               // the job's size
  EXPECT_EQ(js->cameras.size(), 1u);

  // End to end: the batch's frame is the render of the file with both edits written into it.
  write("edited.json",
        replaced(
            replaced(replaced(std::string(kScene), R"("fov_y": 40)", R"("fov_y": 30, "near": 0.5)"),
                     R"("diffuse": [0.6, 0.5, 0.4], "specular": [0.5, 0.5, 0.5], "shininess": 16)",
                     R"("diffuse": [0.2, 0.4, 0.6], "specular": [0.5, 0.5, 0.5], "shininess": 50)"),
            R"("width": 24, "height": 16)", R"("width": 22, "height": 12)"));
  const test::CommandResult b = test::runShadelab(
      "batch " + path("jobs.json") +
      " --progress none -D materials.m.shininess=50 -D output.width=22 -D camera.near=0.5");
  ASSERT_EQ(b.status, 0) << b.output;
  const test::CommandResult r =
      test::runShadelab("render " + path("edited.json") + " -o " + path("edited.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(pixels("b.exr"), pixels("edited.exr"));
}

TEST_F(Overrides, InABatchAnOverridesErrorNamesItAndTheSceneFile) {
  const std::string job = R"({"jobs": [{"scene": "s.json", "output": "b.exr",
    "camera": {"fov_y": 200}}]})";
  Result<JobFile> file = parseJobFile(job, dir / "jobs.json");
  ASSERT_TRUE(file) << file.error().message;
  auto errorWith = [&](std::vector<std::string> overrides) {
    Result<JobScene> js = prepareJobScene(*file, file->jobs[0], LoadOptions{{}, overrides});
    return js ? std::string("(prepared)") : js.error().message;
  };
  // The job's own error keeps its job-file path; -D is named because it was in effect.
  EXPECT_EQ(errorWith({"camera.near=0.5"}), "with -D camera.near: " + path("jobs.json") +
                                                ": jobs[0].camera.fov_y: must be < 180, got 200");
  // -D replacing the job's value takes the blame, and the scene file is named, as `render` would.
  EXPECT_EQ(errorWith({"camera.fov_y=190"}),
            "-D camera.fov_y: " + path("s.json") + ": camera.fov_y: must be < 180, got 190");
  EXPECT_EQ(errorWith({"lights[2].diffuse=[1,1,1]"}),
            "-D lights[2].diffuse: " + path("s.json") +
                ": lights[2]: the scene has 2 lights (lights[0] … lights[1]); -D does not append");
}

} // namespace
} // namespace sl
