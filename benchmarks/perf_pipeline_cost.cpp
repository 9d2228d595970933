// perf_pipeline_cost (a performance program; `shadelab bench` is the accuracy report): what each
// shading pipeline costs, as a ratio to a constant-colour shader drawing the same mesh in the same
// run (../shared/LAVAPIPE.md explains why ratios, not times).
// Default: 1280×720, UV spheres of 32×16, 128×64 and 512×256, 8 point lights, RGBA32F target.
//   perf_pipeline_cost [--size WxH] [--lights N] [--frames N] [--rgba8] [--mesh SEGxRINGS]
//                      [--only NAME,...]   (e.g. --only constant,phong: the others are not drawn;
//                                           their columns print 0)
// Prints, per mesh: median GPU time (timestamps) per pipeline over N frames after 3 warm-up
// frames, the configurations interleaved frame by frame, and the ratio to the constant-colour
// floor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/perf_cli.h"
#include "core/stats.h"
#include "io/scene_loader.h"
#include "render/gpu_session.h"
#include "render/render_frame.h"

using namespace sl;

namespace {

Scene sphereScene(std::uint32_t segments, std::uint32_t rings, int lights) {
  Scene s;
  s.camera.position = {0, 0, 3};
  s.camera.target = {0, 0, 0};
  Material m;
  m.ambient = glm::vec3(0.05f);
  m.diffuse = {0.8f, 0.3f, 0.2f};
  m.specular = glm::vec3(0.5f);
  m.shininess = 32;
  s.materials.push_back(m);
  Object o;
  o.mesh.type = MeshType::Sphere;
  o.mesh.segments = segments;
  o.mesh.rings = rings;
  s.objects.push_back(o);
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.type = LightType::Point;
    const float a = 6.2831853f * float(i) / float(lights);
    l.position = {3.0f * std::cos(a), 1.5f, 3.0f * std::sin(a) + 1.0f};
    l.diffuse = glm::vec3(0.6f / float(lights) * 4.0f);
    l.specular = glm::vec3(0.5f);
    l.attenuation = {1.0f, 0.05f, 0.01f};
    s.lights.push_back(l);
  }
  return s;
}

constexpr int kConfigs = 5;
// phong+fx: the same frame with the environment and shadow code compiled in and unused, the cost
// the on-demand variants avoid.
const char *const kConfigNames[kConfigs] = {"constant", "flat", "gouraud", "phong", "phong+fx"};
const FrameOptions kConfigOptions[kConfigs] = {
    {.constantColor = true, .readback = false},
    {.shading = ShadingMethod::Flat, .readback = false},
    {.shading = ShadingMethod::Gouraud, .readback = false},
    {.shading = ShadingMethod::Phong, .readback = false},
    {.shading = ShadingMethod::Phong, .readback = false, .compileAllEffects = true}};

struct Options {
  perf::CountPair size{1280, 720};
  int lights = 8;
  int frames = 30;
  std::vector<std::string> only; // configuration names; empty: all
  bool rgba8 = false;
  perf::CountPair mesh; // --mesh: this one instead of the three spheres
  CLI::Option *meshOption = nullptr;
};

void defineOptions(CLI::App &app, Options &o) {
  perf::addCountPairOption(app, "--size", o.size, "target size", "WIDTHxHEIGHT", {1, 1},
                           {kMaxImageExtent, kMaxImageExtent});
  app.add_option("--lights", o.lights, "point lights")
      ->check(CLI::Range(0, int(gpu::kMaxLights)))
      ->capture_default_str();
  app.add_option("--frames", o.frames, "timed frames per configuration, after 3 warm-up frames")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_flag("--rgba8", o.rgba8, "an RGBA8 sRGB target instead of RGBA32F");
  o.meshOption = perf::addCountPairOption(
      app, "--mesh", o.mesh, "one UV sphere of SEGMENTSxRINGS instead of 32x16, 128x64 and 512x256",
      "SEGMENTSxRINGS", {3, 2}, {kMaxTessellation, kMaxTessellation});
  app.add_option("--only", o.only, "draw only these configurations (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember({"constant", "flat", "gouraud", "phong", "phong+fx"}));
}

// One row: the mesh's median GPU ms per configuration (0 for those not drawn) and the ratios.
void measureMesh(GpuSession &s, const Options &o, perf::CountPair mesh,
                 const bool (&on)[kConfigs]) {
  const Scene scene = sphereScene(mesh.first, mesh.second, o.lights);
  useScene(s, scene);
  // Interleaved, one frame of each configuration in turn, so that the machine's drift (other
  // jobs, frequency changes) hits them alike and the ratios hold within the run.
  for (int w = 0; w < 3; ++w)
    for (int k = 0; k < kConfigs; ++k)
      if (on[k]) renderFrame(s.renderer, s.scene, scene, s.target, kConfigOptions[k]);
  std::vector<double> t[kConfigs];
  for (int f = 0; f < o.frames; ++f)
    for (int k = 0; k < kConfigs; ++k)
      if (on[k])
        t[k].push_back(renderFrame(s.renderer, s.scene, scene, s.target, kConfigOptions[k]).gpuMs);
  double ms[kConfigs];
  for (int k = 0; k < kConfigs; ++k) ms[k] = on[k] ? median(t[k]) : 0.0;
  std::printf("%4ux%-5u %9llu %9.2f %9.2f %9.2f %9.2f %9.2f   %7.2f %7.2f %7.2f %8.2f\n",
              mesh.first, mesh.second, (unsigned long long)s.scene.triangleCount, ms[0], ms[1],
              ms[2], ms[3], ms[4], ms[1] / ms[0], ms[2] / ms[0], ms[3] / ms[0], ms[4] / ms[3]);
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"what each shading pipeline costs, as a ratio to a constant-colour shader "
               "(a performance program; `shadelab bench` is the accuracy report)",
               "perf_pipeline_cost"};
  Options o;
  defineOptions(app, o);
  if (std::optional<int> exit = perf::parseCommandLine(app, argc, argv)) return *exit;
  bool on[kConfigs];
  for (int k = 0; k < kConfigs; ++k)
    on[k] =
        o.only.empty() || std::find(o.only.begin(), o.only.end(), kConfigNames[k]) != o.only.end();
  const ColorFormat format = o.rgba8 ? ColorFormat::Srgb8 : ColorFormat::Float32;

  GpuSession s;
  if (Result<void> ok = startSession(s, {}); !ok) {
    std::fprintf(stderr, "perf_pipeline_cost: error: %s\n", ok.error().message.c_str());
    return 1;
  }
  useTarget(s, {o.size.first, o.size.second}, format);
  std::printf("device: %s\n", s.context.chosen.name.c_str());
  std::printf("%ux%u, %s target, %d point lights, median GPU ms of %d frames (3 warm-up)\n",
              o.size.first, o.size.second, o.rgba8 ? "RGBA8 sRGB" : "RGBA32F", o.lights, o.frames);
  std::printf("%-10s %9s %9s %9s %9s %9s %9s   %7s %7s %7s %8s\n", "sphere", "triangles",
              "constant", "flat", "gouraud", "phong", "phong+fx", "flat/c", "gour/c", "phong/c",
              "fx/phong");
  const std::vector<perf::CountPair> meshes =
      o.meshOption->count() ? std::vector<perf::CountPair>{o.mesh}
                            : std::vector<perf::CountPair>{{32, 16}, {128, 64}, {512, 256}};
  for (perf::CountPair mesh : meshes) measureMesh(s, o, mesh, on);
  return 0;
}
