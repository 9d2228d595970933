#pragma once
// How an output image was made, recorded in the file itself (docs/scene-format.md "Provenance"):
// the command, the scene file, the shading method(s), the camera, size, samples, exposure and
// tonemap, the shadelab version and the device. The commands fill one Provenance
// (render/output_provenance.h does the scene's part) and hand it to the writers (image_io.h):
//   .exr       one string attribute per entry, named "shadelab:KEY" (OpenImageIO ImageSpec);
//   .png       one text chunk per entry, keyword "shadelab:KEY" (tEXt, or iTXt when the value is
//              not ASCII: tEXt holds Latin-1 only), written by image/png_encoder.h;
//   .tif, .jpg their ImageDescription holds the entries as one JSON object (keys "shadelab:KEY"):
//              OpenImageIO writes no attribute of its own naming to these formats;
//   .hdr, .pfm nothing (neither format has a place for it).
// Every value is text, so each format holds the same bytes and `shadelab info FILE` prints the
// same lines whatever the format. No time stamp: the same command makes the same file, so that
// sharded and unsharded batches, and reruns, stay byte-identical.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace sl {

struct Provenance {
  std::string command; // "render", "batch", "reference", "view"
  std::string job;     // batch: "JOBS.json: jobs[2]" (with its name, when it has one)
  std::string scene;   // the scene or glTF file as the user named it
  std::vector<std::string> overrides; // -D PATH=VALUE settings, in order
  std::string shading;    // "phong"; several "flat, phong" (each object's own); "exact reference"
  std::string camera;     // where the camera came from: "scene", "glTF camera 1", "framing the
                          // model", "turntable frame 3 of 12", "viewer", ...
  std::string cameraPose; // "position (x, y, z), target (...), up (...), fov_y 45" (scene units,
                          // degrees) or "..., ortho_height 2"
  std::uint32_t width = 0, height = 0;
  std::uint32_t samples = 0; // per pixel: MSAA samples (GPU) or the reference's grid (spp)
  std::string exposure;      // stops, as the shortest text that reads back as the float
  std::string tonemap;       // "none", "reinhard", "aces"
  std::string device;        // the Vulkan device's name, or "CPU" for the reference
  std::string driver;        // its driver name and info
  std::string version;       // shadelab's (CMakeLists.txt project(), what --version prints)
};

// "shadelab:" + key names an entry in a file.
inline constexpr std::string_view kProvenancePrefix = "shadelab:";

struct ProvenanceEntry {
  std::string key; // without the prefix: "scene", "size", ...
  std::string value;
};

// The fields as entries, in the order above; empty fields (and samples or size 0) are left out,
// so a default Provenance has none and a writer given one records nothing.
std::vector<ProvenanceEntry> provenanceEntries(const Provenance &p);

// The entries as one JSON object {"shadelab:KEY": "VALUE", ...} (ImageDescription), and back:
// nullopt-like empty result when `text` is not such an object (any other description).
std::string provenanceDescription(const std::vector<ProvenanceEntry> &entries);
std::vector<ProvenanceEntry> parseProvenanceDescription(std::string_view text);

// What a file records: its "shadelab:" entries in the order written (an empty list when it has
// none). Fails with one line naming the file when it cannot be opened or read as an image.
Result<std::vector<ProvenanceEntry>> readProvenance(const std::filesystem::path &path);

} // namespace sl
