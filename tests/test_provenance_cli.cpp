// Provenance (image/provenance.h, docs/scene-format.md "Provenance"): what render, reference and
// batch write is read back by readers that share no code with the writers — OpenImageIO's own
// metadata reading (OpenEXR attributes; libpng's text chunks, for PNG), and the PNG's chunks walked
// by hand with zlib checking each CRC (png_chunks.h) — and holds what the command line asked
// for; `shadelab info FILE` prints the same; a bad FILE is a one-line error; the batch summary
// has each job's.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "png_chunks.h"
#include "run_command.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
using Attributes = std::map<std::string, std::string>;

// 24 × 16 pixels, one sphere (its own method: phong), an ambient and a point light, material "m".
constexpr std::string_view kScene = R"({
  "camera": {"position": [0, 0.5, 4], "target": [0, 0, 0], "fov_y": 40},
  "output": {"width": 24, "height": 16},
  "lights": [{"type": "ambient", "ambient": [0.1, 0.1, 0.1]},
             {"type": "point", "position": [2, 3, 4], "diffuse": [1, 1, 1], "specular": [1, 1, 1]}],
  "materials": {"m": {"diffuse": [0.6, 0.5, 0.4], "specular": [0.5, 0.5, 0.5], "shininess": 16}},
  "objects": [{"material": "m", "mesh": {"type": "sphere", "radius": 1, "segments": 16, "rings": 8}}]
})";

constexpr const char *kPose = "position (0, 0.5, 4), target (0, 0, 0), up (0, 1, 0), fov_y 40";

std::string readFile(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every "shadelab:" string attribute OpenImageIO reads from the file, prefix dropped.
Attributes oiioAttributes(const fs::path &path) {
  Attributes a;
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << path << ": " << OIIO::geterror();
  if (!in) return a;
  for (const OIIO::ParamValue &p : in->spec().extra_attribs) {
    const std::string name = p.name().string();
    if (name.rfind("shadelab:", 0) == 0 && p.type() == OIIO::TypeDesc::STRING)
      a[name.substr(9)] = p.get_ustring().string();
  }
  return a;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// What `shadelab --version` and `shadelab info` say: the truth the files must agree with (asked
// once per process).
std::string version() {
  static const std::string v = [] {
    const test::CommandResult r = test::runShadelab("--version");
    EXPECT_EQ(r.status, 0);
    return trimmed(r.output).substr(std::string("shadelab ").size());
  }();
  return v;
}
std::string chosenDevice() {
  static const std::string device = [] {
    const test::CommandResult r = test::runShadelab("info");
    const std::size_t at = r.output.find("chosen: ");
    EXPECT_NE(at, std::string::npos) << r.output;
    const std::string line = r.output.substr(at, r.output.find('\n', at) - at);
    return line.substr(line.find(": ", 8) + 2); // "chosen: 0: NAME"
  }();
  return device;
}

class Provenance : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) /
          ("provenance_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "s.json") << kScene;
  }
  std::string path(const std::string &name) const { return (dir / name).string(); }
  fs::path dir;
};

const std::string kRenderArgs = " --size 24x16 --samples 4 --shading gouraud --exposure 1.5 "
                                "--tonemap aces -D materials.m.shininess=4";

void expectAsAsked(const Attributes &a, const std::string &scene, const std::string &what) {
  EXPECT_EQ(a.size(), 13u) << what; // every key but a batch's "job"
  EXPECT_EQ(a.at("command"), "render") << what;
  EXPECT_EQ(a.at("scene"), scene) << what;
  EXPECT_EQ(a.at("overrides"), R"(["materials.m.shininess=4"])") << what;
  EXPECT_EQ(a.at("shading"), "gouraud") << what;
  EXPECT_EQ(a.at("camera"), "scene") << what;
  EXPECT_EQ(a.at("camera_pose"), kPose) << what;
  EXPECT_EQ(a.at("size"), "24x16") << what;
  EXPECT_EQ(a.at("samples"), "4") << what;
  EXPECT_EQ(a.at("exposure"), "1.5") << what;
  EXPECT_EQ(a.at("tonemap"), "aces") << what;
  EXPECT_EQ(a.at("device"), chosenDevice()) << what;
  EXPECT_FALSE(a.at("driver").empty()) << what;
  EXPECT_EQ(a.at("version"), version()) << what;
}

TEST_F(Provenance, RenderedExrAndPngHoldWhatTheCommandLineAsked) {
  for (const char *name : {"out.exr", "out.png"}) {
    const test::CommandResult r =
        test::runShadelab("render " + path("s.json") + " -o " + path(name) + kRenderArgs);
    ASSERT_EQ(r.status, 0) << r.output;
    expectAsAsked(oiioAttributes(dir / name), path("s.json"), name);
  }
}

// The PNG's structure by hand: every chunk's CRC (zlib), IHDR first, the text chunks before the
// image data, one per entry plus Software, with keywords as the specification allows, IEND last.
TEST_F(Provenance, PngTextChunksAreWellFormed) {
  const test::CommandResult r =
      test::runShadelab("render " + path("s.json") + " -o " + path("out.png") + kRenderArgs);
  ASSERT_EQ(r.status, 0) << r.output;
  const test::PngChunks png = test::pngChunks(readFile(dir / "out.png"));
  ASSERT_TRUE(png.signatureOk && png.complete);
  ASSERT_FALSE(png.chunks.empty());
  EXPECT_EQ(png.chunks.front().type, "IHDR");
  Attributes text;
  bool seenImage = false;
  for (const test::PngChunk &c : png.chunks) {
    EXPECT_TRUE(c.crcOk) << c.type;
    seenImage = seenImage || c.type == "IDAT";
    if (c.type != "tEXt") continue;
    EXPECT_FALSE(seenImage) << "text after the image data";
    const std::size_t nul = c.data.find('\0');
    ASSERT_NE(nul, std::string::npos);
    ASSERT_TRUE(nul >= 1 && nul <= 79) << c.data;
    for (char ch : c.data.substr(0, nul)) EXPECT_TRUE(ch >= 32 && ch <= 126) << c.data;
    text[c.data.substr(0, nul)] = c.data.substr(nul + 1);
  }
  EXPECT_EQ(text.size(), 14u);
  EXPECT_EQ(text["shadelab:size"], "24x16");
  EXPECT_EQ(text["Software"], "shadelab " + version());
}

// A value that is not ASCII goes into iTXt (UTF-8), which libpng reads back as written.
TEST_F(Provenance, NonAsciiSceneNameIsUtf8InItxt) {
  fs::copy_file(dir / "s.json", dir / "scène.json");
  const test::CommandResult r =
      test::runShadelab("render " + path("scène.json") + " -o " + path("out.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(oiioAttributes(dir / "out.png").at("scene"), path("scène.json"));
  int itxt = 0;
  for (const test::PngChunk &c : test::pngChunks(readFile(dir / "out.png")).chunks)
    itxt += c.type == "iTXt" && c.crcOk && c.data.rfind("shadelab:scene", 0) == 0;
  EXPECT_EQ(itxt, 1);
}

// info prints what OpenImageIO reads, one line each, for EXR, PNG and TIFF (its description).
TEST_F(Provenance, InfoPrintsTheFilesProvenance) {
  for (const char *name : {"out.exr", "out.png", "out.tif"}) {
    const test::CommandResult r =
        test::runShadelab("render " + path("s.json") + " -o " + path(name) + kRenderArgs);
    ASSERT_EQ(r.status, 0) << r.output;
    const test::CommandResult info = test::runShadelab("info " + path(name));
    ASSERT_EQ(info.status, 0) << info.output;
    Attributes printed;
    std::istringstream lines(info.output);
    for (std::string line; std::getline(lines, line);) {
      const std::size_t colon = line.find(": ");
      ASSERT_NE(colon, std::string::npos) << line;
      printed[line.substr(0, colon)] = line.substr(colon + 2);
    }
    expectAsAsked(printed, path("s.json"), name);
    if (std::string(name) != "out.tif") {
      EXPECT_EQ(printed, oiioAttributes(dir / name)) << name;
    }
    const test::CommandResult json = test::runShadelab("info --json " + path(name));
    ASSERT_EQ(json.status, 0) << json.output;
    const nlohmann::json j = nlohmann::json::parse(json.output);
    EXPECT_EQ(j.at("file"), path(name));
    EXPECT_EQ(j.at("provenance").get<Attributes>(), printed) << name;
  }
}

TEST_F(Provenance, InfoOnABadFileIsAOneLineError) {
  std::ofstream(dir / "notes.txt") << "not an image\n";
  std::ofstream(dir / "broken.png") << "\x89PNG\r\n\x1a\n" << std::string(40, 'x');
  for (const char *name : {"missing.png", "notes.txt", "broken.png"}) {
    const test::CommandResult r = test::runShadelab("info " + path(name));
    EXPECT_EQ(r.status, 1) << name << ": " << r.output;
    EXPECT_EQ(r.output.rfind("shadelab: error: " + path(name) + ": ", 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  const test::CommandResult usage = test::runShadelab("info --json");
  EXPECT_EQ(usage.status, 2) << usage.output;
}

// A file without provenance (PFM holds none) says so, and --json gives null.
TEST_F(Provenance, InfoSaysWhenThereIsNone) {
  const test::CommandResult r =
      test::runShadelab("render " + path("s.json") + " -o " + path("out.pfm"));
  ASSERT_EQ(r.status, 0) << r.output;
  const test::CommandResult info = test::runShadelab("info " + path("out.pfm"));
  EXPECT_EQ(info.status, 0) << info.output;
  EXPECT_EQ(info.output, path("out.pfm") + ": no provenance recorded (not written by shadelab, or "
                                           "a format that holds none: .hdr, .pfm, .bmp)\n");
  const test::CommandResult json = test::runShadelab("info --json " + path("out.pfm"));
  EXPECT_TRUE(nlohmann::json::parse(json.output).at("provenance").is_null()) << json.output;
}

// A glTF model's camera: the one --camera picked, or the framing camera without it.
TEST_F(Provenance, GltfRenderRecordsWhichCamera) {
  const fs::path cameras = fs::path(SHADELAB_TEST_DATA_DIR) / "gltf/assimp/cameras/Cameras.gltf";
  if (!fs::exists(cameras)) FAIL() << "missing test data (tests/data): " << cameras;
  for (const std::string camera : {"", "1"}) {
    const test::CommandResult r =
        test::runShadelab("render " + cameras.string() + " --size 16x12 -o " + path("g.png") +
                          (camera.empty() ? "" : " --camera " + camera));
    ASSERT_EQ(r.status, 0) << r.output;
    const Attributes a = oiioAttributes(dir / "g.png");
    EXPECT_EQ(a.at("camera"), camera.empty() ? "framing the model" : "glTF camera " + camera);
    EXPECT_EQ(a.at("scene"), cameras.string());
  }
}

TEST_F(Provenance, ReferenceRecordsItsSamplesAndTheCpu) {
  const test::CommandResult r =
      test::runShadelab("reference " + path("s.json") + " -o " + path("ref.png") +
                        " --size 12x8 --spp 4 "
                        "--threads 2 --tonemap reinhard");
  ASSERT_EQ(r.status, 0) << r.output;
  const Attributes a = oiioAttributes(dir / "ref.png");
  EXPECT_EQ(a.at("command"), "reference");
  EXPECT_EQ(a.at("size"), "12x8");
  EXPECT_EQ(a.at("samples"), "4");
  EXPECT_EQ(a.at("tonemap"), "reinhard");
  EXPECT_EQ(a.at("device"), "CPU (2 threads)");
  EXPECT_EQ(a.at("camera_pose"), kPose);
}

// Each job's entry in the summary, and each frame's file with its own method and camera.
TEST_F(Provenance, BatchSummaryAndFramesRecordTheirJob) {
  std::ofstream(dir / "jobs.json") << R"({"jobs": [{"name": "spin", "scene": "s.json",
    "shading": ["flat", "phong"], "size": [20, 12], "tonemap": "neutral",
    "turntable": {"frames": 2}, "output": "out/{shading}_{frame}.png"}]})";
  const test::CommandResult r =
      test::runShadelab("batch " + path("jobs.json") + " --progress none --summary " +
                        path("summary.json") + " --tonemap aces");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "summary.json"));
  const Attributes job = summary.at("jobs").at(0).at("provenance").get<Attributes>();
  EXPECT_EQ(job.at("command"), "batch");
  EXPECT_EQ(job.at("job"), path("jobs.json") + ": jobs[0] (spin)");
  EXPECT_EQ(job.at("shading"), "flat, phong");
  EXPECT_EQ(job.at("size"), "20x12");
  EXPECT_EQ(job.at("samples"), "1");
  EXPECT_EQ(job.at("tonemap"), "aces"); // the command line wins over the job
  EXPECT_EQ(job.at("device"), chosenDevice());
  EXPECT_EQ(job.count("camera_pose"), 0u); // each frame's own
  const Attributes frame0 = oiioAttributes(dir / "out/phong_0.png");
  const Attributes frame1 = oiioAttributes(dir / "out/phong_1.png");
  EXPECT_EQ(frame1.at("shading"), "phong");
  EXPECT_EQ(oiioAttributes(dir / "out/flat_1.png").at("shading"), "flat");
  EXPECT_EQ(frame0.at("camera"), "turntable frame 0 (0 to 1)");
  EXPECT_EQ(frame1.at("camera"), "turntable frame 1 (0 to 1)");
  EXPECT_EQ(frame0.at("camera_pose"), kPose);
  // Half a turn about y through the target: z changes sign (x is 0 up to rounding).
  EXPECT_NE(frame1.at("camera_pose").find(", 0.5, -4), target (0, 0, 0), up (0, 1, 0), fov_y 40"),
            std::string::npos)
      << frame1.at("camera_pose");
}

} // namespace
} // namespace sl
