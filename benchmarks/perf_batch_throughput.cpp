// perf_batch_throughput (a performance program): what `shadelab batch` sustains on a turntable of
// the default scene to PNG (default: 120 frames at 1280×720), run as a user would run it, through
// the executable:
//   - frames per second with encoding overlapped (--jobs K encoder threads) and serial (--jobs 0),
//     each as a ratio to `render --frames`'s pure render rate (the median CPU time of a frame:
//     record, submit, wait; no encoding);
//   - peak memory (getrusage ru_maxrss of the shadelab process, from its summary) over the short
//     batch and over one ten times longer, which must be about the same (flat);
//   - the time to the first frame written (device, pipelines, first render and encode).
// Prints numbers, asserts nothing (machines are shared and noisy).
//   perf_batch_throughput [--frames N] [--long N] [--size WxH] [--jobs K] [--dir DIR] [--keep]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "benchmarks/perf_cli.h"

namespace fs = std::filesystem;

namespace {

struct Options {
  int frames = 120;
  int longFrames = 1200;
  sl::perf::CountPair size{1280, 720};
  unsigned jobs = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  fs::path dir; // --dir
  bool keep = false;
};

// Runs a command, returning its standard output; exits when it fails.
std::string run(const std::string &command, bool mayFail = false) {
  std::unique_ptr<FILE, int (*)(FILE *)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe.get())) out.append(buf, n);
  const int status = pclose(pipe.release());
  if (!mayFail && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    std::fprintf(stderr, "perf_batch_throughput: failed: %s\n%s", command.c_str(), out.c_str());
    std::exit(1);
  }
  return out;
}

std::string sizeText(const Options &o) {
  return std::to_string(o.size.first) + "x" + std::to_string(o.size.second);
}

struct BatchRun {
  double seconds, steadyFps, firstFrameSeconds, peakMiB;
  int frames;
};

BatchRun batch(const Options &o, int frames, unsigned jobs, const std::string &tag) {
  const fs::path dir = o.dir / tag;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const nlohmann::json jobFile = {
      {"jobs",
       {{{"scene", std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/default.json"},
         {"size", {o.size.first, o.size.second}},
         {"output", "out/tt_{frame:05}.png"},
         {"turntable", {{"frames", frames}}}}}}};
  std::ofstream(dir / "jobs.json") << jobFile.dump(2);
  run(SHADELAB_EXE " batch " + (dir / "jobs.json").string() + " --progress none --jobs " +
      std::to_string(jobs) + " --summary " + (dir / "summary.json").string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  if (!o.keep) fs::remove_all(dir / "out");
  return {s["seconds"], s["frames_per_second"], s["seconds_to_first_frame"], s["peak_memory_mib"],
          s["rendered"]};
}

// `render --frames N`: frames per second from the median CPU time of a frame.
double renderRate(const Options &o) {
  fs::create_directories(o.dir);
  const std::string out = run(SHADELAB_EXE " render " + std::string(SHADELAB_SOURCE_DIR) +
                              "/data/scenes/default.json --size " + sizeText(o) + " --frames " +
                              std::to_string(o.frames) + " -o " + (o.dir / "render.png").string());
  const char *at = std::strstr(out.c_str(), "cpu median ");
  double ms = 0;
  if (!at || std::sscanf(at, "cpu median %lf ms", &ms) != 1 || ms <= 0) {
    std::fprintf(stderr, "perf_batch_throughput: cannot read `render --frames` output:\n%s",
                 out.c_str());
    std::exit(1);
  }
  return 1000.0 / ms;
}

void print(const char *what, const BatchRun &r, double renderFps) {
  std::printf("%-34s %7.2f fps steady (%.2f ×render), %7.2f fps overall, %6.2f s; first frame "
              "%.3f s; peak %.1f MiB\n",
              what, r.steadyFps, r.steadyFps / renderFps, r.frames / r.seconds, r.seconds,
              r.firstFrameSeconds, r.peakMiB);
}

void defineOptions(CLI::App &app, Options &o) {
  app.add_option("--frames", o.frames, "turntable frames of the short batches")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--long", o.longFrames, "frames of the long batch for peak memory (0: none)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  // The upper limit is shadelab's to check (its error ends the run).
  sl::perf::addCountPairOption(app, "--size", o.size, "frame size", "WIDTHxHEIGHT", {1, 1},
                               {~0u, ~0u});
  app.add_option("--jobs", o.jobs, "encoder threads of the overlapped batches")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  sl::perf::addScratchFolderOption(app, o.dir, "shadelab_perf_batch_throughput",
                                   "the job files and images (unless --keep)");
  app.add_flag("--keep", o.keep, "keep the images and the scratch folder");
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"what `shadelab batch` sustains against `render --frames` (a performance program)",
               "perf_batch_throughput"};
  Options o;
  defineOptions(app, o);
  if (std::optional<int> exit = sl::perf::parseCommandLine(app, argc, argv)) return *exit;
  std::printf("%s of the default scene at %s to PNG; %u CPU threads; encoder threads %u\n",
              (std::to_string(o.frames) + "-frame turntable").c_str(), sizeText(o).c_str(),
              std::thread::hardware_concurrency(), o.jobs);
  const double renderFps = renderRate(o);
  std::printf("%-34s %7.2f fps (median CPU time per frame, no encoding)\n", "render --frames",
              renderFps);
  const BatchRun overlapped = batch(o, o.frames, o.jobs, "overlapped");
  print(("batch --jobs " + std::to_string(o.jobs) + " (overlapped)").c_str(), overlapped,
        renderFps);
  const BatchRun serial = batch(o, o.frames, 0, "serial");
  print("batch --jobs 0 (serial)", serial, renderFps);
  std::printf("overlapped / serial: %.2f×\n", overlapped.steadyFps / serial.steadyFps);
  if (o.longFrames > 0) {
    const BatchRun longRun = batch(o, o.longFrames, o.jobs, "long");
    print(("batch " + std::to_string(o.longFrames) + " frames").c_str(), longRun, renderFps);
    std::printf("peak memory: %.1f MiB over %d frames, %.1f MiB over %d frames (%+.1f MiB)\n",
                overlapped.peakMiB, o.frames, longRun.peakMiB, o.longFrames,
                longRun.peakMiB - overlapped.peakMiB);
  }
  if (!o.keep) fs::remove_all(o.dir);
  return 0;
}
