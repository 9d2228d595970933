// batch_throughput: what `shadelab batch` sustains on a turntable of the default scene to PNG
// (default: 120 frames at 1280×720), run as a user would run it, through the executable:
//   - frames per second with encoding overlapped (--jobs K encoder threads) and serial (--jobs 0),
//     each as a ratio to `render --frames`'s pure render rate (the median CPU time of a frame:
//     record, submit, wait; no encoding);
//   - peak memory (getrusage ru_maxrss of the shadelab process, from its summary) over the short
//     batch and over one ten times longer, which must be about the same (flat);
//   - the time to the first frame written (device, pipelines, first render and encode).
// Prints numbers, asserts nothing (machines are shared and noisy).
//   batch_throughput [--frames N] [--long N] [--size WxH] [--jobs K] [--dir DIR] [--keep]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct Options {
  int frames = 120;
  int longFrames = 1200;
  std::string size = "1280x720";
  unsigned jobs = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  fs::path dir = fs::temp_directory_path() / "shadelab_batch_throughput";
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
    std::fprintf(stderr, "batch_throughput: failed: %s\n%s", command.c_str(), out.c_str());
    std::exit(1);
  }
  return out;
}

struct BatchRun {
  double seconds, steadyFps, firstFrameSeconds, peakMiB;
  int frames;
};

BatchRun batch(const Options &o, int frames, unsigned jobs, const std::string &tag) {
  const fs::path dir = o.dir / tag;
  fs::remove_all(dir);
  fs::create_directories(dir);
  unsigned w = 0, h = 0;
  std::sscanf(o.size.c_str(), "%ux%u", &w, &h);
  const nlohmann::json jobFile = {
      {"jobs",
       {{{"scene", std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/default.json"},
         {"size", {w, h}},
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
                              "/data/scenes/default.json --size " + o.size + " --frames " +
                              std::to_string(o.frames) + " -o " + (o.dir / "render.png").string());
  const char *at = std::strstr(out.c_str(), "cpu median ");
  double ms = 0;
  if (!at || std::sscanf(at, "cpu median %lf ms", &ms) != 1 || ms <= 0) {
    std::fprintf(stderr, "batch_throughput: cannot read `render --frames` output:\n%s",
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

} // namespace

int main(int argc, char **argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "batch_throughput: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (a == "--frames")
      o.frames = std::stoi(next());
    else if (a == "--long")
      o.longFrames = std::stoi(next());
    else if (a == "--size")
      o.size = next();
    else if (a == "--jobs")
      o.jobs = unsigned(std::stoul(next()));
    else if (a == "--dir")
      o.dir = next();
    else if (a == "--keep")
      o.keep = true;
    else {
      std::fprintf(stderr, "usage: batch_throughput [--frames N] [--long N] [--size WxH] "
                           "[--jobs K] [--dir DIR] [--keep]\n");
      return 2;
    }
  }
  std::printf("%s of the default scene at %s to PNG; %u CPU threads; encoder threads %u\n",
              (std::to_string(o.frames) + "-frame turntable").c_str(), o.size.c_str(),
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
