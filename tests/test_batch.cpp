// shadelab batch (docs/batch.md): the job file parser, output names, work items and shards, the
// animation cameras and overrides (CPU only), then the executable end to end on small images: a
// broken job among good ones, --resume, shards, turntable frames, and an interrupted batch.
#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>

#include "batch/job_file.h"
#include "batch/job_scene.h"
#include "batch/worker_pool.h"
#include "image/image_io.h"
#include "io/scene_loader.h"
#include "render/scene_reuse.h"

#include "json_keys.h"
#include "run_command.h"

extern char **environ;

namespace sl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kScenes = std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/";

// The issue's example, with its scene paths made absolute.
const std::string kExample = R"({ "jobs": [
    // a comment: job files are JSON with comments
    { "scene": ")" + kScenes +
                             R"(default.json", "output": "out/{job}_{shading}_{frame:04}.png",
      "shading": ["flat", "gouraud", "phong"], "size": [640, 480],
      "turntable": { "frames": 12, "axis": [0, 1, 0] } },
    { "scene": "models/b.glb", "output": "out/b.exr" } ] })";

JobFile parseOk(const std::string &text, const fs::path &source = "dir/jobs.json") {
  Result<JobFile> f = parseJobFile(text, source);
  EXPECT_TRUE(f.ok()) << f.error().message;
  return f.ok() ? *f : JobFile{};
}

std::string parseError(const std::string &text) {
  Result<JobFile> f = parseJobFile(text, "jobs.json");
  if (f) {
    Result<std::vector<WorkItem>> items = workItems(*f);
    return items ? std::string("(no error)") : items.error().message;
  }
  return f.error().message;
}

std::vector<std::string> outputs(std::span<const WorkItem> items) {
  std::vector<std::string> out;
  for (const WorkItem &i : items) out.push_back(i.output.string());
  return out;
}

// ---- the job file ------------------------------------------------------------------------------

TEST(JobFile, ParsesTheIssueExample) {
  const JobFile f = parseOk(kExample);
  ASSERT_EQ(f.jobs.size(), 2u);
  const BatchJob &a = f.jobs[0];
  EXPECT_EQ(a.label, "0");
  EXPECT_EQ(a.shadings.size(), 3u);
  EXPECT_EQ(a.frames, 12u);
  ASSERT_TRUE(a.size && a.turntable);
  EXPECT_EQ(*a.size, glm::uvec2(640, 480));
  EXPECT_EQ(a.turntable->axis, glm::vec3(0, 1, 0));
  EXPECT_EQ(f.jobs[1].scene, fs::path("dir/models/b.glb")) << "scenes resolve against the job file";
  Result<std::vector<WorkItem>> items = workItems(f);
  ASSERT_TRUE(items.ok()) << items.error().message;
  ASSERT_EQ(items->size(), 3u * 12u + 1u);
  EXPECT_EQ(items->front().output, fs::path("dir/out/0_flat_0000.png"));
  EXPECT_EQ((*items)[12].output, fs::path("dir/out/0_gouraud_0000.png"));
  EXPECT_EQ((*items)[35].output, fs::path("dir/out/0_phong_0011.png"));
  EXPECT_EQ(items->back().output, fs::path("dir/out/b.exr"));
  Result<std::vector<WorkItem>> elsewhere = workItems(f, "/scratch/run1");
  ASSERT_TRUE(elsewhere.ok());
  EXPECT_EQ(elsewhere->back().output, fs::path("/scratch/run1/out/b.exr")) << "--out DIR";
}

// A job's "asset_root" (where its scene's glTF models may read files) resolves like "scene",
// against the job file's folder; an empty one is an error.
TEST(JobFile, AssetRootResolvesAgainstTheJobFilesFolder) {
  const JobFile f = parseOk(R"({"jobs": [
    {"scene": "a.json", "output": "a.png", "asset_root": "models"},
    {"scene": "b.json", "output": "b.png", "asset_root": "/srv/assets"},
    {"scene": "c.json", "output": "c.png"}]})");
  ASSERT_EQ(f.jobs.size(), 3u);
  EXPECT_EQ(f.jobs[0].assetRoot, fs::path("dir/models"));
  EXPECT_EQ(f.jobs[1].assetRoot, fs::path("/srv/assets"));
  EXPECT_TRUE(f.jobs[2].assetRoot.empty());
  EXPECT_EQ(parseError(R"({"jobs": [{"scene": "a.json", "output": "a.png", "asset_root": ""}]})"),
            "jobs.json: jobs[0].asset_root: must not be empty");
}

TEST(JobFile, OutputNamesExpandEveryPlaceholder) {
  const JobFile f = parseOk(R"({ "jobs": [
      { "scene": "s/a.json", "output": "x" },
      { "name": "hero", "scene": "s/lecture.json", "camera_path": [{}, {}], "frames": 3,
        "output": "{job}-{index:03}-{scene}-{shading}-{frame}-{frame:04}-{{lit}}.exr" } ] })");
  ASSERT_EQ(f.jobs.size(), 2u);
  EXPECT_EQ(expandOutput(f.jobs[1], std::nullopt, 2), "hero-001-lecture-scene-2-0002-{lit}.exr");
  EXPECT_EQ(expandOutput(f.jobs[1], ShadingMethod::Gouraud, 0),
            "hero-001-lecture-gouraud-0-0000-{lit}.exr");
  EXPECT_EQ(f.jobs[1].frames, 3u);
}

TEST(JobFile, ErrorsAreOneLineNamingTheFileAndField) {
  const std::string s = R"("scene": "a.json")";
  const std::pair<std::string, std::string> cases[] = {
      {R"({ "jobs": [ { )" + s + " } ] }", "jobs.json: jobs[0].output: missing"},
      {R"({ "jobs": [ { "output": "a.png" } ] })", "jobs.json: jobs[0].scene: missing"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "{frame}.png", "turntable": { "frames": 0 } } ] })",
       "jobs.json: jobs[0].turntable.frames: must be ≥ 1, got 0"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "shadng": "flat" } ] })",
       "jobs.json: jobs[0].shadng: unknown field; did you mean 'shading'?"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "{frme}.png" } ] })",
       "jobs.json: jobs[0].output: unknown placeholder {frme}; did you mean 'frame'?"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "turntable": { "frames": 12 } } ] })",
       "jobs.json: jobs[0].output: the job renders 12 frames but the pattern has no {frame}"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "shading": ["flat", "phong"] } ] })",
       "jobs.json: jobs[0].output: the job renders 2 shading methods but the pattern has no "
       "{shading}"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "output": "b.png" } ] })",
       "jobs.json: jobs[0].output: duplicate field"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "shading": "toon" } ] })",
       "jobs.json: jobs[0].shading: unknown shading method 'toon'"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "size": [0, 10] } ] })",
       "jobs.json: jobs[0].size[0]: must be ≥ 1, got 0"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "samples": 3 } ] })",
       "jobs.json: jobs[0].samples: must be a power of two"},
      {R"({ "jobs": [ { )" + s +
           R"(, "output": "a.png", "lights": [ { "type": "point", "attenuation": [0, 0, 0] } ] } ] })",
       "jobs.json: jobs[0].lights[0].attenuation: a + b + c must be > 0"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png", "camera": [0, 1, 2] } ] })",
       "jobs.json: jobs[0].camera: must be an object, got an array of 3 elements"},
      {R"({ "jobs": [ { )" + s +
           R"(, "output": "{frame}.png", "turntable": { "frames": 2 }, "camera_path": [{}] } ] })",
       "jobs.json: jobs[0].camera_path: a job has either a turntable or a camera path, not both"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png" }, { )" + s +
           R"(, "output": "a.png" } ] })",
       "jobs.json: jobs[1].output: 'a.png' is also an output of jobs[0]"},
      {R"({ "jobs": [ { "name": "a/b", )" + s + R"(, "output": "a.png" } ] })",
       "jobs.json: jobs[0].name: 'a/b': names may hold only"},
      {R"({ "jobs": [ { )" + s + R"(, "output": "a.png" )", "jobs.json: parse error at line 1"},
      {R"([1, 2])", "jobs.json: a job file must be a JSON object, got an array of 2 elements"},
  };
  for (const auto &[text, expected] : cases) {
    const std::string message = parseError(text);
    EXPECT_EQ(message.rfind(expected, 0), 0u)
        << "got:      " << message << "\nexpected: " << expected;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// ---- work items and shards ---------------------------------------------------------------------

TEST(Shards, TogetherEqualTheUnshardedSetWithNoOverlap) {
  const std::string text = R"({ "jobs": [
      { "scene": "a.json", "output": "a_{shading}_{frame}.png", "shading": ["flat", "phong"],
        "turntable": { "frames": 5 } },
      { "name": "still", "scene": "b.json", "output": "b.exr" },
      { "scene": "c.json", "output": "c_{frame:03}.png", "camera_path": [{}, {}], "frames": 7 } ] })";
  Result<std::vector<WorkItem>> all = workItems(parseOk(text));
  ASSERT_TRUE(all.ok()) << all.error().message;
  ASSERT_EQ(all->size(), 18u);
  const std::vector<std::string> expected = outputs(*all);
  for (std::uint32_t n = 1; n <= 4; ++n) {
    std::vector<std::string> together;
    std::set<std::string> seen;
    for (std::uint32_t i = 0; i < n; ++i) {
      // Each worker computes the list from the file alone and takes its slice.
      Result<std::vector<WorkItem>> mine = workItems(parseOk(text));
      ASSERT_TRUE(mine.ok());
      const ItemRange r = shardRange(mine->size(), {i, n});
      EXPECT_LE(r.end - r.begin, (18 + n - 1) / n) << "balanced";
      EXPECT_GE(r.end - r.begin, 18 / n) << "balanced";
      for (const std::string &o : outputs(std::span(*mine).subspan(r.begin, r.end - r.begin))) {
        EXPECT_TRUE(seen.insert(o).second) << o << " is in two of " << n << " shards";
        together.push_back(o);
      }
    }
    EXPECT_EQ(together, expected) << n << " shards";
  }
}

TEST(Shards, MoreShardsThanItemsLeavesSomeEmpty) {
  std::size_t covered = 0;
  for (std::uint32_t i = 0; i < 5; ++i) {
    const ItemRange r = shardRange(3, {i, 5});
    EXPECT_EQ(r.begin, covered);
    covered = r.end;
  }
  EXPECT_EQ(covered, 3u);
}

TEST(Shards, ParsesIOverN) {
  Result<Shard> s = parseShard("2/4");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->index, 2u);
  EXPECT_EQ(s->count, 4u);
  for (const char *bad : {"4/4", "-1/4", "a/b", "1/0", "1", "1/4x", "/4"}) {
    Result<Shard> r = parseShard(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().message.rfind("--shard: ", 0), 0u) << r.error().message;
  }
}

// ---- cameras and overrides ---------------------------------------------------------------------

TEST(JobScene, TurntableRotatesAboutTheTargetAndStartsAtTheSceneCamera) {
  Camera base;
  base.position = {0.3f, 1.7f, 4.1f};
  base.target = {0.1f, -0.2f, 0.05f};
  const Turntable t{.frames = 4, .axis = {0, 1, 0}};
  const Camera c0 = turntableCamera(base, t, 0);
  EXPECT_EQ(std::memcmp(&c0, &base, sizeof base), 0) << "frame 0 is the camera itself";
  const Camera half = turntableCamera(base, t, 2); // 180°
  EXPECT_NEAR(half.position.x - base.target.x, -(base.position.x - base.target.x), 1e-5f);
  EXPECT_NEAR(half.position.z - base.target.z, -(base.position.z - base.target.z), 1e-5f);
  EXPECT_FLOAT_EQ(half.position.y, base.position.y);
  const Camera quarter = turntableCamera(base, t, 1); // 90° counter-clockwise seen from +y
  EXPECT_NEAR(quarter.position.x - base.target.x, base.position.z - base.target.z, 1e-5f);
  EXPECT_NEAR(glm::length(quarter.position - quarter.target),
              glm::length(base.position - base.target), 1e-5f);
  EXPECT_NEAR(glm::length(quarter.up - base.up), 0.0f, 1e-6f) << "up along the axis stays";
}

TEST(JobScene, CameraPathInterpolatesLinearlyFromFirstToLastKey) {
  Camera a, b;
  a.position = {0, 0, 4};
  b.position = {4, 2, 0};
  b.fovYDegrees = 65;
  const std::vector<Camera> keys{a, b};
  EXPECT_EQ(cameraPathCamera(keys, 5, 0).position, a.position);
  EXPECT_EQ(cameraPathCamera(keys, 5, 4).position, b.position);
  const Camera mid = cameraPathCamera(keys, 5, 2);
  EXPECT_EQ(mid.position, glm::vec3(2, 1, 2));
  EXPECT_FLOAT_EQ(mid.fovYDegrees, 55.0f);
}

class JobSceneFiles : public ::testing::Test {
protected:
  Result<JobScene> prepare(const std::string &jobFields) {
    const std::string text = R"({ "jobs": [ { "scene": ")" + kScenes +
                             R"(default.json", "output": "{frame}.png", )" + jobFields + " } ] }";
    Result<JobFile> f = parseJobFile(text, "jobs.json");
    if (!f) return f.error();
    file = *f;
    return prepareJobScene(file, file.jobs[0]);
  }
  JobFile file;
};

TEST_F(JobSceneFiles, OverridesReplaceOnlyWhatTheyName) {
  Result<JobScene> js = prepare(R"("size": [64, 48], "camera": { "fov_y": 50 },
      "materials": { "shiny_red": { "diffuse": [0, 0, 1] } },
      "lights": [ { "type": "ambient", "ambient": [1, 1, 1] } ],
      "turntable": { "frames": 3 })");
  ASSERT_TRUE(js.ok()) << js.error().message;
  const Scene &s = js->scene;
  EXPECT_EQ(s.output.width, 64u);
  EXPECT_EQ(s.output.height, 48u);
  EXPECT_FLOAT_EQ(s.camera.fovYDegrees, 50.0f);
  EXPECT_EQ(s.camera.position, glm::vec3(0, 1.8f, 7.2f)) << "the scene's, not overridden";
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, LightType::Ambient);
  const auto red = std::find_if(s.materials.begin(), s.materials.end(),
                                [](const Material &m) { return m.name == "shiny_red"; });
  ASSERT_NE(red, s.materials.end());
  EXPECT_EQ(red->diffuse, glm::vec3(0, 0, 1));
  EXPECT_FLOAT_EQ(red->shininess, 40.0f) << "the fields not named keep the scene's values";
  ASSERT_EQ(js->cameras.size(), 3u);
  EXPECT_EQ(std::memcmp(&js->cameras[0], &s.camera, sizeof(Camera)), 0);
  EXPECT_NE(js->cameras[1].position, js->cameras[0].position);
}

TEST_F(JobSceneFiles, MaterialOverridesKeepEveryFieldTheyDoNotName) {
  // The overrides patch the scene file's JSON, so fields beyond the Phong ones (here the
  // environment's reflect and refract) survive.
  const std::string text = R"({ "jobs": [ { "scene": ")" + kScenes +
                           R"(environment.json", "output": "e.png",
      "materials": { "glass": { "diffuse": [0.5, 0, 0] }, "default": { "diffuse": [0, 1, 0] } } } ] })";
  Result<JobFile> f = parseJobFile(text, "jobs.json");
  ASSERT_TRUE(f.ok()) << f.error().message;
  Result<JobScene> js = prepareJobScene(*f, f->jobs[0]);
  ASSERT_TRUE(js.ok()) << js.error().message;
  const auto glass = std::find_if(js->scene.materials.begin(), js->scene.materials.end(),
                                  [](const Material &m) { return m.name == "glass"; });
  ASSERT_NE(glass, js->scene.materials.end());
  EXPECT_EQ(glass->diffuse, glm::vec3(0.5f, 0, 0));
  EXPECT_FLOAT_EQ(glass->reflect, 1.0f);
  EXPECT_FLOAT_EQ(glass->refractAmount, 0.9f);
  EXPECT_TRUE(glass->fresnel);
  EXPECT_EQ(js->scene.source, fs::path(kScenes + "environment.json"));
}

TEST_F(JobSceneFiles, OverrideErrorsNameTheJobField) {
  const std::pair<std::string, std::string> cases[] = {
      {R"("materials": { "shiny_rd": { "diffuse": [0, 0, 1] } })",
       "jobs.json: jobs[0].materials.shiny_rd: " + kScenes +
           "default.json has no material 'shiny_rd'; did you mean 'shiny_red'?"},
      {R"("materials": { "floor": { "shininess": -1 } })",
       "jobs.json: jobs[0].materials.floor.shininess: must be ≥ 0, got -1"},
      {R"("camera": { "fov": 30 })",
       "jobs.json: jobs[0].camera.fov: unknown field; did you mean 'fov_y'?"},
      {R"("camera": { "target": [0, 1.8, 7.2] })",
       "jobs.json: jobs[0].camera.target: must differ from camera.position"},
      {R"("camera_path": [ {}, { "position": [0, 3, 0], "target": [0, 0, 0] } ])",
       "jobs.json: jobs[0].camera_path[1].up: must not be parallel to the view direction"},
  };
  for (const auto &[fields, expected] : cases) {
    Result<JobScene> js = prepare(fields);
    ASSERT_FALSE(js.ok()) << fields;
    EXPECT_EQ(js.error().message.rfind(expected, 0), 0u)
        << "got:      " << js.error().message << "\nexpected: " << expected;
  }
}

TEST(JobScene, AMissingGltfModelFailsTheJobNamingTheFile) {
  Result<JobFile> f = parseJobFile(
      R"({ "jobs": [ { "scene": "models/b.glb", "output": "b.exr" } ] })", "jobs.json");
  ASSERT_TRUE(f.ok());
  Result<JobScene> js = prepareJobScene(*f, f->jobs[0]);
  ASSERT_FALSE(js.ok());
  EXPECT_NE(js.error().message.find("models/b.glb"), std::string::npos) << js.error().message;
  EXPECT_EQ(js.error().message.find('\n'), std::string::npos) << js.error().message;
}

// What a job may change and still share the previous job's upload: per-frame and per-target
// values only, and material values the draws carry; anything else means a new upload.
TEST(SceneReuse, OnlyWhatTheUploadDoesNotHoldMayDiffer) {
  Result<Scene> loaded = loadSceneFile(kScenes + "shadows.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Scene base = *loaded;
  const std::pair<const char *, void (*)(Scene &)> whole[] = {
      {"same", [](Scene &) {}},
      {"camera", [](Scene &s) { s.camera.position.x += 1; }},
      {"size", [](Scene &s) { s.output.width = 40; }},
      {"samples", [](Scene &s) { s.output.samples = 4; }},
      {"display transform",
       [](Scene &s) {
         s.output.exposure = 1.5f;
         s.output.tonemap = Tonemap::Aces;
       }},
      {"light colour", [](Scene &s) { s.lights[1].diffuse = glm::vec3(1, 0, 0); }},
  };
  for (const auto &[what, change] : whole) {
    Scene next = base;
    change(next);
    EXPECT_EQ(sceneReuse(base, next), SceneReuse::Whole) << what;
  }
  Scene blue = base;
  blue.materials[1].diffuse = glm::vec3(0, 0, 1);
  blue.materials[1].specularModel = SpecularModel::Blinn;
  EXPECT_EQ(sceneReuse(base, blue), SceneReuse::Materials);
  const std::pair<const char *, void (*)(Scene &)> none[] = {
      {"shadows off", [](Scene &s) { s.lights[1].shadows.enabled = false; }},
      {"shadow resolution", [](Scene &s) { s.lights[1].shadows.resolution = 2048; }},
      {"a light fewer", [](Scene &s) { s.lights.pop_back(); }},
      {"texture", [](Scene &s) { s.materials[1].texture = TextureRef{}; }},
      {"object moved", [](Scene &s) { s.objects[1].transform.position.y += 1; }},
      {"shading", [](Scene &s) { s.output.shading = ShadingMethod::Flat; }},
      {"environment", [](Scene &s) { s.environment.enabled = true; }},
  };
  for (const auto &[what, change] : none) {
    Scene next = base;
    change(next);
    EXPECT_EQ(sceneReuse(base, next), SceneReuse::None) << what;
  }
}

TEST(WorkerPool, BoundsTheTasksInFlightAndRunsThemAll) {
  std::atomic<int> inFlight{0}, peak{0}, ran{0};
  {
    WorkerPool pool(2, 3);
    for (int i = 0; i < 40; ++i) {
      const int now = ++inFlight; // counted from before submit() until the task ends
      peak = std::max(peak.load(), now);
      pool.submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++ran;
        --inFlight;
      });
    }
    pool.wait();
    EXPECT_EQ(ran, 40);
  }
  EXPECT_LE(peak, 2 + 3 + 1) << "threads + queue capacity + the one being submitted";
}

#ifdef __linux__
// The batch's encoders run at nice 19 (worker_pool.cpp); the caller's thread keeps its own.
TEST(WorkerPool, BackgroundThreadsRunAtTheLowestPriority) {
  const auto niceOfThisThread = [] {
    return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
  };
  const int caller = niceOfThisThread();
  std::atomic<int> normal{-100}, background{-100};
  {
    WorkerPool pool(1, 1);
    pool.submit([&] { normal = niceOfThisThread(); });
    pool.wait();
  }
  {
    WorkerPool pool(1, 1, WorkerPool::Priority::Background);
    pool.submit([&] { background = niceOfThisThread(); });
    pool.wait();
  }
  EXPECT_EQ(normal, caller);
  EXPECT_EQ(background, 19);
  EXPECT_EQ(niceOfThisThread(), caller);
}
#endif

// The batch's PNG path: RGB straight from the readback buffer, level 1, unfiltered rows. The
// pixels must be exactly those given, whatever the level and filter.
TEST(ImageIo, FastPngLevelsKeepEveryPixelExactly) {
  const std::uint32_t w = 97, h = 61; // odd sizes: no row padding assumptions
  std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4), rgb(std::size_t(w) * h * 3);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i)
    for (int c = 0; c < 4; ++c) {
      state = state * 1664525u + 1013904223u; // noise, and a gradient in red
      const auto v = std::uint8_t(c == 0 ? (i % w) * 255 / w : state >> 24);
      rgba[4 * i + c] = v;
      if (c < 3) rgb[3 * i + c] = v;
    }
  std::vector<std::uint8_t> converted(rgb.size());
  rgbaToRgb8(rgba.data(), std::size_t(w) * h, converted.data());
  EXPECT_EQ(converted, rgb);

  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "imageio_fast_png";
  fs::create_directories(dir);
  const auto decoded = [](const fs::path &path) {
    auto in = OIIO::ImageInput::open(path.string());
    std::vector<std::uint8_t> px;
    if (!in || in->spec().nchannels != 3) return px;
    px.resize(std::size_t(in->spec().width) * in->spec().height * 3);
    if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data())) px.clear();
    return px;
  };
  for (int level : {-1, 0, 1, 6, 9}) {
    const fs::path a = dir / fmt::format("rgba_{}.png", level);
    const fs::path b = dir / fmt::format("rgb_{}.png", level);
    ASSERT_TRUE(writeImage8(a, w, h, rgba, level).ok()) << level;
    ASSERT_TRUE(writeImageRgb8(b, w, h, rgb, level).ok()) << level;
    EXPECT_EQ(decoded(a), rgb) << "level " << level;
    EXPECT_EQ(decoded(b), rgb) << "level " << level;
  }
  EXPECT_FALSE(writeImageRgb8(dir / "short.png", w, h, std::span(rgb).first(rgb.size() - 1), 1))
      << "a buffer of the wrong size is an error, not a read past its end";
  EXPECT_FALSE(fs::exists(dir / "short.png"));
}

// ---- the executable, end to end ----------------------------------------------------------------

using CliRun = test::CommandResult;

CliRun shadelab(const std::string &args) { return test::runShadelab(args); }

class BatchCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) /
          ("batch_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  fs::path write(const std::string &name, const std::string &text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  Json summary(const fs::path &path) const {
    std::ifstream in(path);
    return Json::parse(in, nullptr, false);
  }
  // Every file under `d`, relative to it.
  std::set<std::string> files(const fs::path &d) const {
    std::set<std::string> out;
    if (!fs::exists(d)) return out;
    for (auto &e : fs::recursive_directory_iterator(d))
      if (e.is_regular_file()) out.insert(fs::relative(e.path(), d).string());
    return out;
  }
  fs::path dir;
};

TEST_F(BatchCli, BrokenJobIsReportedTheOthersRenderAndResumeRendersNothingNew) {
  write("bad.json", R"({ "lights": [ { "type": "point", "attenuation": [0, 0, 0] } ] })");
  const fs::path jobs = write("jobs.json", R"({ "jobs": [
      { "name": "spin", "scene": ")" + kScenes +
                                               R"(default.json", "size": [64, 48],
        "output": "out/{job}_{shading}_{frame:02}.png", "shading": ["flat", "phong"],
        "turntable": { "frames": 3 } },
      { "name": "broken", "scene": "bad.json", "output": "out/broken.png" },
      { "scene": ")" + kScenes + R"(lecture_example.json", "size": [32, 24],
        "output": "out/{job}_lecture.exr" } ] })");
  CliRun r = shadelab("batch " + jobs.string() + " --progress log --summary " +
                      (dir / "s1.json").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("jobs[1] (broken) failed: " + (dir / "bad.json").string() +
                          ": lights[0].attenuation"),
            std::string::npos)
      << r.output;
  const std::set<std::string> expected = {
      "spin_flat_00.png",  "spin_flat_01.png",  "spin_flat_02.png", "spin_phong_00.png",
      "spin_phong_01.png", "spin_phong_02.png", "2_lecture.exr"};
  EXPECT_EQ(files(dir / "out"), expected) << "no temporary or partial files either";
  Json s = summary(dir / "s1.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["exit_status"], 1);
  EXPECT_EQ(test::keysNotSnakeCase(s), std::vector<std::string>{}) << "one JSON naming style";
  EXPECT_EQ(s["rendered"], 7);
  ASSERT_EQ(s["jobs"].size(), 3u);
  EXPECT_EQ(s["jobs"][0]["status"], "ok");
  EXPECT_EQ(s["jobs"][0]["outputs"].size(), 6u);
  EXPECT_EQ(s["jobs"][1]["status"], "failed");
  EXPECT_NE(s["jobs"][1]["error"].get<std::string>().find("a + b + c must be > 0"),
            std::string::npos);
  EXPECT_EQ(s["jobs"][2]["status"], "ok");
  Result<ImageF> lecture = readImage(dir / "out" / "2_lecture.exr");
  ASSERT_TRUE(lecture.ok());
  EXPECT_NEAR(lecture->at(16, 12).r, 0.3535f, 1e-4f);

  const auto stamp = fs::last_write_time(dir / "out" / "spin_flat_00.png");
  r = shadelab("batch " + jobs.string() + " --resume --progress none --summary " +
               (dir / "s2.json").string());
  EXPECT_EQ(r.status, 1) << "the broken job still fails\n" << r.output;
  s = summary(dir / "s2.json");
  EXPECT_EQ(s["rendered"], 0) << "--resume renders nothing new";
  EXPECT_EQ(s["resumed"], 7);
  EXPECT_EQ(s["jobs"][0]["outputs"].size(), 6u);
  EXPECT_EQ(fs::last_write_time(dir / "out" / "spin_flat_00.png"), stamp);
  EXPECT_EQ(files(dir / "out"), expected);
  r = shadelab("batch " + jobs.string() + " --resume --list");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output, (dir / "out" / "broken.png").string() + "\n") << "only the missing output";
}

TEST_F(BatchCli, ShardsRenderDisjointSlicesThatTogetherAreTheWholeBatch) {
  const fs::path jobs =
      write("jobs.json", R"({ "jobs": [
      { "scene": ")" + kScenes +
                             R"(default.json", "size": [32, 24],
        "output": "{shading}_{frame}.png", "shading": ["gouraud", "phong"],
        "turntable": { "frames": 3 } },
      { "scene": ")" + kScenes +
                             R"(lecture_example.json", "size": [32, 24], "output": "l.png" } ] })");
  CliRun all = shadelab("batch " + jobs.string() + " --list --out " + (dir / "all").string());
  ASSERT_EQ(all.status, 0) << all.output;
  std::set<std::string> unsharded;
  for (std::size_t at = 0, nl; (nl = all.output.find('\n', at)) != std::string::npos; at = nl + 1)
    unsharded.insert(fs::path(all.output.substr(at, nl - at)).filename().string());
  ASSERT_EQ(unsharded.size(), 7u);
  std::set<std::string> together;
  for (int i = 0; i < 3; ++i) {
    const fs::path out = dir / ("shard" + std::to_string(i));
    CliRun r = shadelab("batch " + jobs.string() + " --progress none --summary " +
                        (dir / "s.json").string() + " --shard " + std::to_string(i) + "/3 --out " +
                        out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::set<std::string> mine = files(out);
    EXPECT_GE(mine.size(), 2u);
    for (const std::string &f : mine)
      EXPECT_TRUE(together.insert(f).second) << f << " was rendered by two shards";
  }
  EXPECT_EQ(together, unsharded);
}

TEST_F(BatchCli, TurntableFramesDifferAndFrameZeroIsTheRenderOfTheSceneCamera) {
  const fs::path jobs = write("jobs.json", R"({ "jobs": [
      { "name": "tt", "scene": ")" + kScenes + R"(default.json", "size": [64, 48],
        "shading": "phong", "output": "tt_{frame}.png", "turntable": { "frames": 3 } } ] })");
  CliRun r = shadelab("batch " + jobs.string() + " --progress none --summary " +
                      (dir / "s.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::size_t pipelines = summary(dir / "s.json")["pipelines"]["created"];
  EXPECT_GE(pipelines, 1u);
  r = shadelab("render " + kScenes + "default.json --size 64x48 --shading phong -o " +
               (dir / "render.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<ImageF> frames;
  for (int f = 0; f < 3; ++f) {
    Result<ImageF> img = readImage(dir / ("tt_" + std::to_string(f) + ".png"));
    ASSERT_TRUE(img.ok()) << img.error().message;
    frames.push_back(*img);
  }
  Result<ImageF> single = readImage(dir / "render.png");
  ASSERT_TRUE(single.ok());
  EXPECT_TRUE(frames[0].pixels == single->pixels) << "frame 0 must equal `render` exactly";
  EXPECT_FALSE(frames[0].pixels == frames[1].pixels);
  EXPECT_FALSE(frames[1].pixels == frames[2].pixels);

  // Pipelines are created for the first frame only: a longer turntable creates no more.
  const fs::path longer = write("longer.json", R"({ "jobs": [
      { "scene": ")" + kScenes + R"(default.json", "size": [64, 48], "shading": "phong",
        "output": "long/{frame}.png", "turntable": { "frames": 12 } } ] })");
  r = shadelab("batch " + longer.string() + " --progress none --summary " +
               (dir / "s12.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(summary(dir / "s12.json")["pipelines"]["created"], pipelines);
}

TEST_F(BatchCli, JobsSharingASceneKeepTheirOwnOverrides) {
  // The three jobs share one upload of the scene; each must still see only its own materials.
  const std::string job = R"("scene": ")" + kScenes + R"(default.json", "size": [48, 32])";
  const fs::path jobs = write("jobs.json", R"({ "jobs": [
      { )" + job + R"(, "output": "plain.png" },
      { )" + job + R"(, "output": "blue.png",
        "materials": { "shiny_red": { "diffuse": [0, 0, 1], "ambient": [0, 0, 0.2] } } },
      { )" + job + R"(, "output": "plain_again.png" } ] })");
  CliRun r = shadelab("batch " + jobs.string() + " --progress none --summary " +
                      (dir / "s.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  Result<ImageF> plain = readImage(dir / "plain.png"), blue = readImage(dir / "blue.png"),
                 again = readImage(dir / "plain_again.png");
  ASSERT_TRUE(plain.ok() && blue.ok() && again.ok());
  EXPECT_FALSE(plain->pixels == blue->pixels) << "the material override was not applied";
  EXPECT_TRUE(plain->pixels == again->pixels) << "the override leaked into the next job";
}

// ---- jobs on one scene file, in every order ---------------------------------------------------

// A job on shadows.json (three shadowed lights): its fields beyond scene and output.
struct JobVariant {
  std::string name;
  Json fields;
  int upload; // variants with the same number share an upload (render/scene_reuse.h)
};

std::vector<JobVariant> shadowSceneVariants() {
  const std::string size = R"("size": [48, 32])";
  const std::string unshadowed = R"("lights": [
      { "type": "ambient", "ambient": [0.08, 0.08, 0.09] },
      { "type": "directional", "direction": [-0.6, -1.0, -0.45], "diffuse": [0.7, 0.65, 0.55] },
      { "type": "point", "position": [-1.8, 1.6, 1.2], "diffuse": [0.6, 0.35, 0.2] } ])";
  const std::pair<std::string, std::string> fields[] = {
      {"authored", size},
      {"unshadowed", size + ", " + unshadowed},
      {"blue_clay", size + R"(, "materials": { "clay": { "diffuse": [0.2, 0.3, 0.9] } })"},
      {"checker_clay", size + R"(, "materials": { "clay": { "texture": { "checker": {} } } })"},
      {"camera", size + R"(, "camera": { "position": [2.5, 2.0, 4.0] })"},
      {"size", R"("size": [40, 24])"},
      {"msaa4", size + R"(, "samples": 4)"},
  };
  const int uploads[] = {0, 1, 0, 2, 0, 0, 0};
  std::vector<JobVariant> variants;
  for (std::size_t i = 0; i < std::size(fields); ++i)
    variants.push_back({fields[i].first, Json::parse("{" + fields[i].second + "}"), uploads[i]});
  return variants;
}

// The job's overrides written into the scene file by hand: what `render` renders as the truth.
Json overriddenScene(Json scene, const Json &job) {
  if (job.contains("lights")) scene["lights"] = job["lights"];
  if (job.contains("camera")) scene["camera"].update(job["camera"]);
  if (job.contains("materials"))
    for (const auto &[name, fields] : job["materials"].items())
      scene["materials"][name].update(fields);
  scene["output"]["width"] = job["size"][0];
  scene["output"]["height"] = job["size"][1];
  if (job.contains("samples")) scene["output"]["samples"] = job["samples"];
  return scene;
}

// The jobs of one batch: variant `a` twice, then every other variant with `a` after it
// (a, a, b, a, c, a, …). A batch per variant makes every ordered pair consecutive, each variant
// the first job of a process (whose state a stale cache would keep), and each one follow it.
std::vector<int> starOrder(int a, int n) {
  std::vector<int> order{a, a};
  for (int b = 0; b < n; ++b)
    if (b != a) order.insert(order.end(), {b, a});
  return order;
}

// Batches of the variants, each frame compared bit for bit with `render` of its variant's scene.
class BatchOrders : public BatchCli {
protected:
  struct Batch {
    std::vector<int> order; // variants, as the jobs
    fs::path jobFile, summaryFile;
    std::size_t uploads = 1; // expected: consecutive jobs of one upload class share one
  };
  // The job file of `order` on `scene`; jobs are named LABEL_K_VARIANT.
  Batch writeBatch(const std::string &label, const std::vector<int> &order,
                   const std::string &scene) {
    Batch b{order, dir / (label + "_jobs.json"), dir / (label + "_summary.json")};
    Json jobs = Json::array();
    for (std::size_t k = 0; k < order.size(); ++k) {
      Json job = variants[order[k]].fields;
      job["name"] = jobName(label, k, order[k]);
      job["scene"] = scene;
      job["output"] = "out/{job}.exr";
      jobs.push_back(job);
      if (k > 0 && variants[order[k]].upload != variants[order[k - 1]].upload) ++b.uploads;
    }
    write(b.jobFile.filename().string(), Json{{"jobs", jobs}}.dump(2));
    return b;
  }
  std::string jobName(const std::string &label, std::size_t k, int variant) const {
    return fmt::format("{}_{:02}_{}", label, k, variants[variant].name);
  }
  void expectEqualsTruth(const std::string &job, int variant, const std::string &after) {
    Result<ImageF> frame = readImage(dir / "out" / (job + ".exr"));
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    const ImageF &want = truth[variant];
    ASSERT_EQ(frame->pixels.size(), want.pixels.size()) << job;
    float maxError = 0;
    for (std::size_t i = 0; i < want.pixels.size(); ++i)
      for (int c = 0; c < 4; ++c)
        maxError = std::max(maxError, std::abs(frame->pixels[i][c] - want.pixels[i][c]));
    EXPECT_EQ(std::memcmp(frame->pixels.data(), want.pixels.data(),
                          want.pixels.size() * sizeof(glm::vec4)),
              0)
        << job << after << " differs from `render` of its scene: max error " << maxError;
  }
  std::vector<JobVariant> variants = shadowSceneVariants();
  std::vector<ImageF> truth; // per variant
};

TEST_F(BatchOrders, EveryPairOfJobsOnOneSceneInBothOrdersRendersWhatRenderDoes) {
  // shadows.json with 128² shadow maps: at 1024² the batches take 2.5 times the CPU time.
  std::ifstream in(kScenes + "shadows.json");
  Json authored = Json::parse(in, nullptr, true, /*ignore_comments=*/true);
  for (Json &light : authored["lights"]) {
    if (!light.contains("shadows")) continue;
    if (!light["shadows"].is_object()) light["shadows"] = Json::object(); // was `true`
    light["shadows"]["resolution"] = 128;
  }
  const std::string scene = write("shadows.json", authored.dump()).string();
  // Each variant's truth: `render` of the scene file with its overrides written in.
  for (const JobVariant &v : variants) {
    const fs::path file = write(v.name + "_scene.json", overriddenScene(authored, v.fields).dump());
    const fs::path image = dir / (v.name + "_render.exr");
    CliRun r = shadelab("render " + file.string() + " -o " + image.string());
    ASSERT_EQ(r.status, 0) << r.output;
    Result<ImageF> img = readImage(image);
    ASSERT_TRUE(img.ok()) << img.error().message;
    truth.push_back(*img);
  }
  std::vector<Batch> batches;
  std::set<std::pair<int, int>> pairs;
  for (int a = 0; a < int(variants.size()); ++a) {
    const Batch &b = batches.emplace_back(
        writeBatch(variants[a].name, starOrder(a, int(variants.size())), scene));
    for (std::size_t k = 1; k < b.order.size(); ++k) pairs.emplace(b.order[k - 1], b.order[k]);
    CliRun r = shadelab("batch " + b.jobFile.string() + " --progress none --summary " +
                        b.summaryFile.string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (std::size_t k = 0; k < b.order.size(); ++k)
      expectEqualsTruth(jobName(variants[a].name, k, b.order[k]), b.order[k],
                        k ? " after " + variants[b.order[k - 1]].name : " (first)");
  }
  EXPECT_EQ(pairs.size(), variants.size() * variants.size()) << "every ordered pair, (a, a) too";
  // Throughput: a job whose scene needs nothing new on the GPU reuses the previous upload.
  for (const Batch &b : batches) {
    const Json scenes = summary(b.summaryFile).value("scenes", Json::object());
    EXPECT_EQ(scenes.value("uploaded", std::int64_t(-1)), std::int64_t(b.uploads)) << b.jobFile;
    EXPECT_EQ(scenes.value("reused", std::int64_t(-1)), std::int64_t(b.order.size() - b.uploads))
        << b.jobFile;
  }
}

TEST_F(BatchCli, SigintStopsAfterTheFramesInFlightLeavingOnlyCompleteFiles) {
  const fs::path jobs = write("jobs.json", R"({ "jobs": [
      { "scene": ")" + kScenes + R"(default.json", "size": [64, 48],
        "output": "out/f_{frame:05}.png", "turntable": { "frames": 20000 } } ] })");
  const std::string exe = SHADELAB_EXE, log = (dir / "log.txt").string();
  const std::string summaryPath = (dir / "s.json").string();
  std::vector<std::string> args = {exe,      "batch", jobs.string(), "--progress", "log",
                                   "--jobs", "2",     "--summary",   summaryPath};
  std::vector<char *> argv;
  for (std::string &a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Interrupt once frames are being written (the start-up compiles shaders first).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (files(dir / "out").size() < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int raw = 0;
  ASSERT_EQ(::waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw)) << "it must stop cleanly, not die of the signal";
  EXPECT_EQ(WEXITSTATUS(raw), 128 + SIGINT);
  const std::set<std::string> written = files(dir / "out");
  EXPECT_GE(written.size(), 5u);
  EXPECT_LT(written.size(), 20000u);
  for (const std::string &name : written) {
    EXPECT_EQ(name.rfind("f_", 0), 0u) << name << ": a temporary file was left behind";
    Result<ImageF> img = readImage(dir / "out" / name);
    ASSERT_TRUE(img.ok()) << name << ": " << img.error().message;
    EXPECT_EQ(img->width, 64u);
  }
  const Json s = summary(summaryPath);
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_EQ(s["rendered"].get<std::size_t>(), written.size()) << "every frame in flight finished";
  EXPECT_EQ(s["jobs"][0]["status"], "interrupted");
}

} // namespace
} // namespace sl
