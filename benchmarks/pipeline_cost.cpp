// bench_pipelines: what each shading pipeline costs, as a ratio to a constant-colour shader
// drawing the same mesh in the same run (../shared/LAVAPIPE.md explains why ratios, not times).
// Default: 1280×720, UV spheres of 32×16, 128×64 and 512×256, 8 point lights, RGBA32F target.
//   bench_pipelines [--size WxH] [--lights N] [--frames N] [--rgba8] [--mesh SEGxRINGS]
//                   [--only NAME,...]   (e.g. --only constant,phong: the others are not drawn;
//                                        their columns print 0)
// Prints, per mesh: median GPU time (timestamps) per pipeline over N frames after 3 warm-up
// frames, the configurations interleaved frame by frame, and the ratio to the constant-colour
// floor.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace

int main(int argc, char **argv) {
  std::uint32_t width = 1280, height = 720;
  int lights = 8, frames = 30;
  std::string only; // comma-separated configuration names; empty: all
  ColorFormat format = ColorFormat::Float32;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> meshes = {{32, 16}, {128, 64}, {512, 256}};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc)
      std::sscanf(argv[++i], "%ux%u", &width, &height);
    else if (!std::strcmp(argv[i], "--lights") && i + 1 < argc)
      lights = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else if (!std::strcmp(argv[i], "--rgba8"))
      format = ColorFormat::Srgb8;
    else if (!std::strcmp(argv[i], "--mesh") && i + 1 < argc) {
      std::uint32_t seg = 0, rings = 0;
      std::sscanf(argv[++i], "%ux%u", &seg, &rings);
      meshes = {{seg, rings}};
    } else {
      std::fprintf(stderr, "usage: bench_pipelines [--size WxH] [--lights N] [--frames N] "
                           "[--rgba8] [--mesh SEGxRINGS] [--only NAME,...]\n");
      return 2;
    }
  }
  Result<GpuContext> context = createContext({});
  if (!context) {
    std::fprintf(stderr, "bench_pipelines: error: %s\n", context.error().message.c_str());
    return 1;
  }
  Result<Renderer> renderer = createRenderer(*context);
  if (!renderer) {
    std::fprintf(stderr, "bench_pipelines: error: %s\n", renderer.error().message.c_str());
    return 1;
  }
  OffscreenTarget target = createOffscreenTarget(*context, {width, height}, format);
  std::printf("device: %s\n", context->chosen.name.c_str());
  std::printf("%ux%u, %s target, %d point lights, median GPU ms of %d frames (3 warm-up)\n", width,
              height, format == ColorFormat::Float32 ? "RGBA32F" : "RGBA8 sRGB", lights, frames);
  std::printf("%-10s %9s %9s %9s %9s %9s %9s   %7s %7s %7s %8s\n", "sphere", "triangles",
              "constant", "flat", "gouraud", "phong", "phong+fx", "flat/c", "gour/c", "phong/c",
              "fx/phong");
  for (auto [seg, rings] : meshes) {
    Scene scene = sphereScene(seg, rings, lights);
    GpuScene gpuScene = uploadScene(*renderer, scene);
    // phong+fx: the same frame with the environment and shadow code
    // compiled in and unused, the cost the on-demand variants avoid.
    constexpr int kConfigs = 5;
    const FrameOptions options[kConfigs] = {
        {.constantColor = true, .readback = false},
        {.shading = ShadingMethod::Flat, .readback = false},
        {.shading = ShadingMethod::Gouraud, .readback = false},
        {.shading = ShadingMethod::Phong, .readback = false},
        {.shading = ShadingMethod::Phong, .readback = false, .compileAllEffects = true}};
    // Interleaved, one frame of each configuration in turn, so that the machine's drift (other
    // jobs, frequency changes) hits them alike and the ratios hold within the run.
    const char *names[kConfigs] = {"constant", "flat", "gouraud", "phong", "phong+fx"};
    bool on[kConfigs];
    for (int k = 0; k < kConfigs; ++k)
      on[k] = only.empty() ||
              ("," + only + ",").find(std::string(",") + names[k] + ",") != std::string::npos;
    for (int w = 0; w < 3; ++w)
      for (int k = 0; k < kConfigs; ++k)
        if (on[k]) renderFrame(*renderer, gpuScene, scene, target, options[k]);
    std::vector<double> t[kConfigs];
    for (int f = 0; f < frames; ++f)
      for (int k = 0; k < kConfigs; ++k)
        if (on[k])
          t[k].push_back(renderFrame(*renderer, gpuScene, scene, target, options[k]).gpuMs);
    double ms[kConfigs];
    for (int k = 0; k < kConfigs; ++k) ms[k] = on[k] ? median(t[k]) : 0.0;
    std::printf("%4ux%-5u %9llu %9.2f %9.2f %9.2f %9.2f %9.2f   %7.2f %7.2f %7.2f %8.2f\n", seg,
                rings, (unsigned long long)gpuScene.triangleCount, ms[0], ms[1], ms[2], ms[3],
                ms[4], ms[1] / ms[0], ms[2] / ms[0], ms[3] / ms[0], ms[4] / ms[3]);
    destroyGpuScene(*renderer, gpuScene);
  }
  destroyOffscreenTarget(*context, target);
  destroyRenderer(*renderer);
  destroyContext(*context);
  return 0;
}
