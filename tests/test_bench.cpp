// The accuracy benchmark: the GPU Phong image converges to the exact reference as tessellation
// rises, and `shadelab bench --quick` writes every output with one row per configuration.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "gpu_fixture.h"
#include "image/metrics.h"
#include "reference/exact_reference.h"
#include "scene/scene_loader.h"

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

} // namespace
} // namespace sl::test
