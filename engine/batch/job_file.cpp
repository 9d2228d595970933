#include "batch/job_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch/job_messages.h"
#include "core/text.h"
#include "io/json_reader.h"
#include "io/scene_loader.h"
#include "io/scene_values.h"

namespace sl {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// The job file's checks on the JSON-with-path layer (io/json_reader.h) the scene loader uses,
// in its wording (docs/scene-format.md).

// Unknown fields are listed even after a spelling hint.
void checkJobFields(const JsonNode &object, FieldNames allowed) {
  checkFields(object, allowed, {.unknown = UnknownField::HintAndList});
}

// A number the renderer stores as a float.
double readNumber32(const JsonNode &n) {
  const double v = numberValue(n);
  if (!std::isfinite(v) || std::fabs(v) > 3.4e38)
    failAt(n, fmt::format("must be a finite 32-bit float, got {}", v));
  return v;
}

glm::vec3 readJobVec3(const JsonNode &n) {
  const auto a = readArray<3>(n, "numbers", readNumber32);
  return {float(a[0]), float(a[1]), float(a[2])};
}

// ---- output patterns ---------------------------------------------------------------------------

OutputPattern::Field placeholderField(std::string_view name) {
  using F = OutputPattern::Field;
  if (name == "job") return F::Job;
  if (name == "index") return F::Index;
  if (name == "scene") return F::Scene;
  if (name == "shading") return F::Shading;
  if (name == "frame") return F::Frame;
  return F::Literal; // unknown
}

// "{frame:04}" and the like; "{{" and "}}" are literal braces.
OutputPattern parsePattern(const JsonNode &n) {
  OutputPattern p;
  p.text = readString(n);
  if (p.text.empty()) failAt(n, "must not be empty");
  std::string literal;
  auto flush = [&] {
    if (!literal.empty()) p.parts.push_back({OutputPattern::Field::Literal, literal, 0});
    literal.clear();
  };
  const std::string &t = p.text;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if ((t[i] == '{' || t[i] == '}') && i + 1 < t.size() && t[i + 1] == t[i]) {
      literal += t[i++];
      continue;
    }
    if (t[i] == '}') failAt(n, fmt::format("unmatched '}}' at character {}; write '}}}}'", i + 1));
    if (t[i] != '{') {
      literal += t[i];
      continue;
    }
    const std::size_t close = t.find('}', i);
    if (close == std::string::npos)
      failAt(n, fmt::format("unmatched '{{' at character {}; write '{{{{'", i + 1));
    const std::string body = t.substr(i + 1, close - i - 1);
    const std::size_t colon = body.find(':');
    const std::string name = body.substr(0, colon);
    OutputPattern::Part part{placeholderField(name), {}, 0};
    if (part.field == OutputPattern::Field::Literal)
      failAt(n, fmt::format("unknown placeholder {{{}}}{}; expected {{job}}, {{index}}, "
                            "{{scene}}, {{shading}} or {{frame}}",
                            name,
                            spellingHint(name, std::array<std::string_view, 5>{
                                                   "job", "index", "scene", "shading", "frame"})));
    if (colon != std::string::npos) {
      const std::string spec = body.substr(colon + 1);
      const bool digits = spec.size() >= 2 && spec.size() <= 3 && spec[0] == '0' &&
                          std::all_of(spec.begin() + 1, spec.end(), ::isdigit);
      const bool numeric =
          part.field == OutputPattern::Field::Frame || part.field == OutputPattern::Field::Index;
      if (!digits || !numeric || std::stoi(spec) < 1 || std::stoi(spec) > 20)
        failAt(n, fmt::format("{{{}}}: unsupported format ':{}'; only {{frame}} and {{index}} "
                              "take one, a zero-padded width such as {{frame:04}}",
                              name, spec));
      part.width = std::uint32_t(std::stoi(spec));
    }
    flush();
    p.parts.push_back(part);
    i = close;
  }
  flush();
  return p;
}

// ---- jobs --------------------------------------------------------------------------------------

constexpr std::string_view kFileFields[] = {"comment", "jobs"};
constexpr std::string_view kJobFields[] = {
    "name",      "comment",   "scene",       "output",  "shading",   "size",
    "samples",   "linear",    "exposure",    "tonemap", "camera",    "lights",
    "materials", "turntable", "camera_path", "frames",  "asset_root"};
constexpr std::string_view kTurntableFields[] = {"frames", "axis", "degrees"};

std::vector<JobShading> readShadings(const JsonNode &n) {
  std::vector<JsonNode> names;
  if (n->is_array()) {
    if (n->empty()) failAt(n, "must list at least one method");
    for (std::size_t i = 0; i < n->size(); ++i) names.push_back(element(n, i));
  } else {
    names.push_back(n);
  }
  std::vector<JobShading> out;
  for (const JsonNode &e : names) {
    if (!e->is_string())
      failAt(e, "must be a shading method (\"flat\", \"gouraud\", \"phong\") or an array of "
                "them, got " +
                    describeJson(*e));
    const std::string name = e->get<std::string>();
    const std::optional<ShadingMethod> m = parseShadingMethod(name);
    if (!m)
      failAt(e, fmt::format("unknown shading method '{}'; expected flat, gouraud or phong", name));
    if (std::find(out.begin(), out.end(), JobShading(m)) != out.end())
      failAt(e, fmt::format("'{}' is listed twice", name));
    out.push_back(m);
  }
  return out;
}

glm::uvec2 readSize(const JsonNode &n) {
  const auto size = readArray<2>(n, "integers [width, height]", [](const JsonNode &e) {
    return readIntegerIn(e, 1, kMaxImageExtent);
  });
  return {size[0], size[1]};
}

Turntable readTurntable(const JsonNode &n) {
  checkJobFields(n, kTurntableFields);
  Turntable t;
  const JsonNode frames = member(n, "frames");
  if (!frames) failAt(frames, "missing; a turntable needs a frame count");
  t.frames = readIntegerIn(frames, 1, kMaxBatchFrames);
  if (const JsonNode f = member(n, "axis")) {
    const glm::dvec3 axis(readJobVec3(f));
    if (!(glm::length(axis) > 0.0)) failAt(f, "must not be zero-length");
    t.axis = glm::vec3(axis / glm::length(axis));
  }
  if (const JsonNode f = member(n, "degrees")) t.degrees = float(readNumber32(f));
  return t;
}

// A camera object (the scene file's camera fields) kept as text. Its fields are the scene
// format's, so the scene loader checks them when the job starts (job_scene.h).
std::string readCameraFields(const JsonNode &n) {
  expectObject(n);
  return n->dump();
}

std::vector<CameraKey> readCameraPath(const JsonNode &n) {
  if (!n->is_array() || n->empty())
    failAt(n, "must be an array of at least one key (camera fields), got " + describeJson(*n));
  std::vector<CameraKey> keys;
  for (std::size_t i = 0; i < n->size(); ++i) keys.push_back({readCameraFields(element(n, i))});
  return keys;
}

std::string readMaterialOverrides(const JsonNode &n) {
  if (!n->is_object())
    failAt(n,
           "must be an object mapping material names to material fields, got " + describeJson(*n));
  forEachMember(n, [](const std::string &, const JsonNode &fields) { expectObject(fields); });
  return n->dump();
}

void checkName(const JsonNode &n, const std::string &name) {
  if (name.empty()) failAt(n, "must not be empty");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      failAt(n, fmt::format("'{}': names may hold only letters, digits, '_', '-' and '.' "
                            "(they become part of file names)",
                            name));
}

// Which placeholders the output must have so that every work item gets its own file.
void checkPatternCovers(const BatchJob &job, const JsonNode &output) {
  using F = OutputPattern::Field;
  if (job.shadings.size() > 1 && !job.output.uses(F::Shading))
    failAt(output, fmt::format("the job renders {} shading methods but the pattern has no "
                               "{{shading}}, so they would overwrite each other",
                               job.shadings.size()));
  if (job.frames > 1 && !job.output.uses(F::Frame))
    failAt(output, fmt::format("the job renders {} frames but the pattern has no {{frame}}, so "
                               "they would overwrite each other",
                               job.frames));
}

BatchJob readJob(const JsonNode &n, std::uint32_t index, const JobFile &file,
                 const fs::path &source) {
  checkJobFields(n, kJobFields);
  BatchJob job;
  job.index = index;
  job.fieldPath = n.path;
  if (const JsonNode f = member(n, "comment")) readString(f);
  if (const JsonNode f = member(n, "name")) {
    job.name = readString(f);
    checkName(f, job.name);
  }
  job.label = job.name.empty() ? std::to_string(index) : job.name;
  const JsonNode scene = member(n, "scene");
  if (!scene) failAt(scene, "missing; every job needs a scene file");
  const std::string scenePath = readString(scene);
  if (scenePath.empty()) failAt(scene, "must not be empty");
  job.scene = fs::path(scenePath).is_absolute() ? fs::path(scenePath) : file.directory / scenePath;
  if (const JsonNode f = member(n, "asset_root")) {
    const std::string root = readString(f);
    if (root.empty()) failAt(f, "must not be empty");
    job.assetRoot = fs::path(root).is_absolute() ? fs::path(root) : file.directory / root;
  }
  const JsonNode output = member(n, "output");
  if (!output) failAt(output, "missing; every job needs an output file pattern");
  job.output = parsePattern(output);
  if (const JsonNode f = member(n, "shading")) job.shadings = readShadings(f);
  if (const JsonNode f = member(n, "size")) job.size = readSize(f);
  if (const JsonNode f = member(n, "samples")) {
    job.samples = readIntegerIn(f, 1, 64);
    // Which powers of two a device offers is checked when the job starts.
    if ((*job.samples & (*job.samples - 1)) != 0)
      failAt(f, fmt::format("must be a power of two (1, 2, 4, 8, ...), got {}", *job.samples));
  }
  if (const JsonNode f = member(n, "linear")) job.linear = readBool(f);
  if (const JsonNode f = member(n, "exposure")) job.exposure = readExposure(f);
  if (const JsonNode f = member(n, "tonemap")) job.tonemap = readTonemap(f);
  if (const JsonNode f = member(n, "camera")) job.cameraOverride = readCameraFields(f);
  if (const JsonNode f = member(n, "materials")) job.materialsOverride = readMaterialOverrides(f);
  if (const JsonNode f = member(n, "lights")) {
    // They replace the scene's whole, so the scene loader can check them now, exactly like a
    // scene file's.
    const FieldOrigin origin{"lights", f.path};
    Result<Scene> lights = parseSceneFragment(Json{{"lights", *f}}.dump(), source, {&origin, 1});
    if (!lights) throw lights.error();
    job.lightsOverride = f->dump();
  }
  const JsonNode turntable = member(n, "turntable");
  const JsonNode path = member(n, "camera_path");
  const JsonNode frames = member(n, "frames");
  if (turntable && path) failAt(path, "a job has either a turntable or a camera path, not both");
  if (frames && !path)
    failAt(frames, turntable ? "give the turntable's frames in turntable.frames"
                             : "applies only to a camera_path");
  if (turntable) {
    job.turntable = readTurntable(turntable);
    job.frames = job.turntable->frames;
  }
  if (path) {
    job.cameraPath = readCameraPath(path);
    job.frames =
        frames ? readIntegerIn(frames, 1, kMaxBatchFrames) : std::uint32_t(job.cameraPath.size());
  }
  checkPatternCovers(job, output);
  return job;
}

JobFile readJobFile(const JsonNode &root, const fs::path &source) {
  if (!root->is_object())
    failAt("", "a job file must be a JSON object, got " + describeJson(*root));
  checkJobFields(root, kFileFields);
  if (const JsonNode f = member(root, "comment")) readString(f);
  JobFile file;
  file.path = source;
  file.directory = source.parent_path();
  const JsonNode jobs = member(root, "jobs");
  if (!jobs) failAt(jobs, "missing; a job file lists its renders in \"jobs\": [...]");
  if (!jobs->is_array()) failAt(jobs, "must be an array of jobs, got " + describeJson(*jobs));
  std::map<std::string, std::string> names; // name -> field path of the job that has it
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const JsonNode n = element(jobs, i);
    file.jobs.push_back(readJob(n, std::uint32_t(i), file, source));
    const std::string &name = file.jobs.back().name;
    if (name.empty()) continue;
    auto [it, added] = names.emplace(name, n.path);
    if (!added)
      failAt(member(n, "name"), fmt::format("'{}' is also the name of {}", name, it->second));
  }
  return file;
}

} // namespace

bool OutputPattern::uses(Field f) const {
  return std::any_of(parts.begin(), parts.end(), [f](const Part &p) { return p.field == f; });
}

Result<JobFile> parseJobFile(std::string_view text, const fs::path &source) {
  JobFile file;
  // A lights fragment read by the scene loader throws its Error, a whole message.
  Result<void> read =
      readJsonText(text, source, [&](const JsonNode &root) { file = readJobFile(root, source); });
  if (!read) return read.error();
  return file;
}

Result<JobFile> loadJobFile(const fs::path &path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fileError(path, "", "cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fileError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return parseJobFile(text.str(), path);
}

std::string shadingName(JobShading shading) { return shading ? toString(*shading) : "scene"; }

std::string expandOutput(const BatchJob &job, JobShading shading, std::uint32_t frame) {
  using F = OutputPattern::Field;
  std::string out;
  for (const OutputPattern::Part &p : job.output.parts) {
    switch (p.field) {
    case F::Literal:
      out += p.text;
      break;
    case F::Job:
      out += job.label;
      break;
    case F::Index:
      out += fmt::format("{:0{}}", job.index, p.width);
      break;
    case F::Scene:
      out += job.scene.stem().string();
      break;
    case F::Shading:
      out += shadingName(shading);
      break;
    case F::Frame:
      out += fmt::format("{:0{}}", frame, p.width);
      break;
    }
  }
  return out;
}

Result<std::vector<WorkItem>> workItems(const JobFile &file, const fs::path &outputRoot) {
  const fs::path root = outputRoot.empty() ? file.directory : outputRoot;
  std::vector<WorkItem> items;
  std::map<std::string, std::uint32_t> owners; // normalised output path -> job index
  for (const BatchJob &job : file.jobs)
    for (const JobShading &shading : job.shadings)
      for (std::uint32_t frame = 0; frame < job.frames; ++frame) {
        const fs::path name = expandOutput(job, shading, frame);
        WorkItem item{job.index, shading, frame, name.is_absolute() ? name : root / name};
        if (item.output.filename().empty() || item.output.filename() == "." ||
            item.output.filename() == "..")
          return fileError(file.path, job.fieldPath + ".output",
                           fmt::format("'{}' does not name a file", name.string()));
        auto [it, added] = owners.emplace(item.output.lexically_normal().string(), job.index);
        if (!added)
          return fileError(file.path, job.fieldPath + ".output",
                           fmt::format("'{}' is also an output of {}", item.output.string(),
                                       file.jobs[it->second].fieldPath));
        items.push_back(std::move(item));
      }
  return items;
}

Result<Shard> parseShard(std::string_view text) {
  unsigned long long i = 0, n = 0;
  char slash = 0, extra = 0;
  const std::string s(text);
  if (std::sscanf(s.c_str(), "%llu%c%llu%c", &i, &slash, &n, &extra) != 3 || slash != '/' ||
      !std::isdigit(static_cast<unsigned char>(s[0])))
    return Error{fmt::format("--shard: expected I/N with 0 ≤ I < N (e.g. 0/4), got '{}'", s)};
  if (n < 1 || n > 1000000)
    return Error{fmt::format("--shard: N must be in 1..1000000, got '{}'", s)};
  if (i >= n)
    return Error{fmt::format("--shard: I must be < N (I counts from 0: 0/{} … {}/{}), got '{}'", n,
                             n - 1, n, s)};
  return Shard{std::uint32_t(i), std::uint32_t(n)};
}

ItemRange shardRange(std::size_t total, Shard shard) {
  const auto bound = [&](std::uint64_t i) {
    return std::size_t((unsigned __int128)(total)*i / shard.count);
  };
  return {bound(shard.index), bound(shard.index + 1)};
}

} // namespace sl
