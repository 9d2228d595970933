// The accuracy benchmark: the GPU Phong image converges to the exact reference as tessellation
// rises, and `shadelab bench --quick` writes every output with one row per configuration; its
// effects section has every row with finite, positive values.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "gpu_fixture.h"
#include "image/metrics.h"
#include "reference/exact_reference.h"
#include "io/scene_loader.h"

#include "run_command.h"

namespace sl::test {
namespace {

namespace fs = std::filesystem;

TEST_F(GpuTest, PhongConvergesToTheExactReferenceWithTessellation) {
  Result<Scene> loaded =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/bench_sphere.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  Scene scene = *loaded;
  scene.output.width = 320;
  scene.output.height = 240;
  const ImageF ref = renderExactReference(scene).image;
  double previous = 1e9;
  for (std::uint32_t segments : {8u, 16u, 32u, 64u, 128u, 256u}) {
    scene.objects[0].mesh.segments = segments;
    scene.objects[0].mesh.rings = segments / 2;
    const ImageF gpu = render(scene, {.shading = ShadingMethod::Phong});
    Result<ImageMetrics> m = compareImages(gpu, ref, CompareMask::BothCovered);
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_LT(m->rmse, previous) << segments
                                 << " segments: the error must fall as tessellation rises";
    EXPECT_EQ(m->nonFinite, 0u);
    previous = m->rmse;
    if (segments == 256u) {
      // At 256×128 the mesh deviates from the sphere by < 1e-4 radii; what is left is float
      // rounding and interpolation across the (small) triangles.
      EXPECT_LT(m->rmse, 2e-3) << "finest level too far from the exact image";
      EXPECT_LT(m->coverageMismatch, 60u);
    }
  }
}

TEST(Bench, QuickRunWritesEveryOutputWithARowPerConfiguration) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "bench_quick";
  fs::remove_all(dir);
  const CommandResult run =
      runShadelab("bench --quick --out " + dir.string() +
                  " " SHADELAB_SOURCE_DIR "/data/scenes/bench_sphere.json " SHADELAB_SOURCE_DIR
                  "/data/scenes/default.json");
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char *f :
       {"results.json", "results.csv", "report.md", "error_vs_time.png", "time_vs_resolution.png",
        "time_vs_lights.png", "silhouette_vs_tessellation.png", "images.png"})
    EXPECT_TRUE(fs::exists(dir / f) && fs::file_size(dir / f) > 100) << f;
  std::ifstream in(dir / "results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j.at("device").get<std::string>().empty());
  // --quick: 3 tessellations + 1 resolution + 2 light counts, × 3 methods, × 2 scenes.
  ASSERT_EQ(j.at("rows").size(), 2u * (3 + 1 + 2) * 3);
  for (const auto &row : j.at("rows")) {
    for (const char *field :
         {"scene", "sweep", "method", "width", "height", "triangles", "lights", "gpu_ms_median",
          "gpu_ms_p10", "gpu_ms_p90", "cpu_ms_median", "shading_rmse", "shading_max",
          "silhouette_pixels", "fragment_invocations"})
      ASSERT_TRUE(row.contains(field)) << field;
    EXPECT_GT(row.at("gpu_ms_median").get<double>(), 0.0);
    EXPECT_GE(row.at("shading_rmse").get<double>(), 0.0);
    EXPECT_LE(row.at("gpu_ms_p10").get<double>(), row.at("gpu_ms_p90").get<double>());
  }
  std::ifstream csv(dir / "results.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);)
    if (!line.empty() && line[0] != '#') ++lines;
  EXPECT_EQ(lines, 1 + j.at("rows").size()); // header + rows
}

double number(const nlohmann::json &row, const char *field) {
  EXPECT_TRUE(row.contains(field)) << field << " missing in " << row.dump();
  return row.contains(field) && row.at(field).is_number() ? row.at(field).get<double>()
                                                          : std::nan("");
}

// A finite, positive number: what every time and ratio of the effects section must be.
void expectPositive(const nlohmann::json &row, const char *field) {
  const double v = number(row, field);
  EXPECT_TRUE(std::isfinite(v) && v > 0.0) << field << " = " << v << " in " << row.dump();
}

std::size_t csvRows(const fs::path &file) {
  std::ifstream csv(file);
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);)
    if (!line.empty() && line[0] != '#') ++lines;
  return lines == 0 ? 0 : lines - 1; // less the header
}

// The effects section of `--quick`: every row there, with finite, positive times and ratios; what
// the shadow maps and MSAA must improve, improved. Speed is not asserted (docs/benchmarks.md).
TEST(Bench, QuickEffectsSectionMeasuresEveryEffect) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "bench_quick_effects";
  fs::remove_all(dir);
  const CommandResult run = runShadelab("bench --quick --section effects --out " + dir.string());
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream in(dir / "results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j.at("rows").empty()) << "--section effects runs no sweep";
  const nlohmann::json &e = j.at("effects");

  const nlohmann::json &costs = e.at("costs");
  std::vector<std::string> effects;
  for (const auto &row : costs) {
    effects.push_back(row.at("effect").get<std::string>());
    for (const char *f : {"gpu_ms_median", "gpu_ms_p10", "gpu_ms_p90", "ratio_to_baseline"})
      expectPositive(row, f);
    EXPECT_LE(number(row, "gpu_ms_p10"), number(row, "gpu_ms_p90"));
  }
  ASSERT_GE(effects.size(), 4u);
  EXPECT_EQ(effects[0], "baseline");
  EXPECT_EQ(effects[1], "shadows");
  EXPECT_EQ(effects[2], "environment");
  EXPECT_EQ(effects[3].rfind("msaa", 0), 0u) << effects[3];
  EXPECT_DOUBLE_EQ(number(costs[0], "ratio_to_baseline"), 1.0);
  EXPECT_GT(number(costs[3], "samples"), 1.0);

  const nlohmann::json &unused = e.at("unused");
  ASSERT_EQ(unused.size(), 2u);
  for (const auto &row : unused) {
    for (const char *f : {"on_demand_ms", "compiled_in_ms", "ratio"}) expectPositive(row, f);
    EXPECT_NEAR(number(row, "ratio"), number(row, "on_demand_ms") / number(row, "compiled_in_ms"),
                1e-9);
  }

  // Per scene: cold, warm and warm without a pipeline cache, the same pipelines each time; the
  // shadows scene needs more than the baseline (the shadow pass).
  const nlohmann::json &pipelines = e.at("pipelines");
  ASSERT_EQ(pipelines.size(), 3u * 2); // --quick: the baseline and the shadows scene
  const char *const caches[] = {"cold", "warm", "warm-mesa-only"};
  std::map<std::string, double> coldCount;
  for (std::size_t i = 0; i < pipelines.size(); ++i) {
    const auto &row = pipelines[i];
    EXPECT_EQ(row.at("cache").get<std::string>(), caches[i % 3]);
    expectPositive(row, "pipelines");
    expectPositive(row, "total_ms");
    EXPECT_GE(number(row, "first_frame_ms"), number(row, "total_ms")) << "creation is in it";
    EXPECT_EQ(number(row, "pipelines"), number(pipelines[i - i % 3], "pipelines")) << row.dump();
    if (i % 3 == 0) coldCount[row.at("scene").get<std::string>()] = number(row, "pipelines");
    if (i % 3 == 2) {
      EXPECT_EQ(number(row, "cache_file_bytes"), 0.0) << "cache off, yet a file";
    } else {
      EXPECT_GT(number(row, "cache_file_bytes"), 0.0) << "no pipeline cache saved";
    }
  }
  EXPECT_GT(coldCount["shadows"], coldCount["baseline"]) << "no shadow pipeline";

  // Shadows off first; every map resolution closer to the shadow rays than no shadows at all.
  const nlohmann::json &shadow = e.at("shadow_resolution");
  ASSERT_GE(shadow.size(), 2u);
  EXPECT_EQ(number(shadow[0], "resolution"), 0.0);
  for (std::size_t i = 0; i < shadow.size(); ++i) {
    const auto &row = shadow[i];
    expectPositive(row, "gpu_ms_median");
    expectPositive(row, "ratio_to_no_shadows");
    expectPositive(row, "rmse");
    EXPECT_TRUE(std::isfinite(number(row, "shadow_pass_ms")));
    if (i > 0) {
      EXPECT_LT(number(row, "rmse"), 0.5 * number(shadow[0], "rmse"))
          << "a shadow map of " << row.at("resolution") << "² does not approach the shadow rays";
    }
  }

  // MSAA: 1 sample first; more samples, less coverage error against 4×4 supersampling.
  const nlohmann::json &msaa = e.at("msaa");
  ASSERT_GE(msaa.size(), 2u);
  EXPECT_EQ(number(msaa[0], "samples"), 1.0);
  for (const auto &row : msaa) {
    expectPositive(row, "gpu_ms_median");
    expectPositive(row, "coverage_error_pixels");
    expectPositive(row, "rmse");
  }
  EXPECT_LT(number(msaa.back(), "coverage_error_pixels"),
            0.6 * number(msaa[0], "coverage_error_pixels"));

  for (const char *section : {"costs", "unused", "pipelines", "shadow_resolution", "msaa"})
    EXPECT_EQ(csvRows(dir / fmt::format("effects_{}.csv", section)), e.at(section).size())
        << section;
  std::ifstream md(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char *heading : {"## Effects on demand", "(a)/(b)", "warm-mesa-only",
                              "shadows ms (with − without)", "coverage error px"})
    EXPECT_NE(report.find(heading), std::string::npos) << heading;
}

} // namespace
} // namespace sl::test
