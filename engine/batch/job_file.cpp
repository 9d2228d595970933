#include "batch/job_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <unordered_set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch/job_messages.h"
#include "io/json_describe.h"
#include "io/scene_loader.h"

namespace sl {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Fields = std::span<const std::string_view>;

// Thrown while reading, caught in parseJobFile and turned into an Error.
struct JobFileError {
  std::string path;
  std::string problem;
};

[[noreturn]] void fail(std::string path, std::string problem) {
  throw JobFileError{std::move(path), std::move(problem)};
}

// ---- field paths and values (the scene loader's conventions, docs/scene-format.md) -------------

std::string keyPath(std::string_view parent, std::string_view key) {
  const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!plain) return fmt::format("{}[{}]", parent, Json(std::string(key)).dump());
  return parent.empty() ? std::string(key) : fmt::format("{}.{}", parent, key);
}

std::string indexPath(std::string_view parent, std::size_t i) {
  return fmt::format("{}[{}]", parent, i);
}

// Follows the parser to know the path of the value being read, so that duplicate keys (which
// nlohmann would collapse) and number overflow (which it reports without a position) name a field.
class ParsePath {
public:
  void onEvent(Json::parse_event_t event, const Json &parsed) {
    using E = Json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      started();
      frames_.push_back({event == E::array_start, 0, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      frames_.pop_back();
    } else if (event == E::key) {
      frames_.back().key = parsed.get<std::string>();
      if (!frames_.back().keys.insert(frames_.back().key).second)
        fail(current(), "duplicate field");
    } else if (event == E::value) {
      started();
    }
  }
  std::string current() const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame &f = frames_[i];
      const std::size_t index = i + 1 < frames_.size() ? f.elements - 1 : f.elements;
      path = f.array ? indexPath(path, index) : keyPath(path, f.key);
    }
    return path;
  }

private:
  struct Frame {
    bool array;
    std::size_t elements;
    std::string key;
    std::unordered_set<std::string> keys;
  };
  void started() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
  }
  std::vector<Frame> frames_;
};

std::string describe(const Json &j) { return describeJson(j); }

struct Node {
  const Json *json;
  std::string path;
  const Json &operator*() const { return *json; }
  const Json *operator->() const { return json; }
};

std::optional<Node> member(const Node &object, std::string_view key) {
  auto it = object->find(std::string(key));
  if (it == object->end()) return std::nullopt;
  return Node{&*it, keyPath(object.path, key)};
}

Node element(const Node &array, std::size_t i) {
  return Node{&(*array)[i], indexPath(array.path, i)};
}

void expectObject(const Node &n) {
  if (!n->is_object()) fail(n.path, "must be an object, got " + describe(*n));
}

void checkFields(const Node &object, Fields allowed) {
  for (auto it = object->begin(); it != object->end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string expected;
    for (std::string_view a : allowed) expected += (expected.empty() ? "" : ", ") + std::string(a);
    fail(keyPath(object.path, it.key()), fmt::format("unknown field{}; expected one of: {}",
                                                     spellingHint(it.key(), allowed), expected));
  }
}

std::string readString(const Node &n) {
  if (!n->is_string()) fail(n.path, "must be a string, got " + describe(*n));
  return n->get<std::string>();
}

bool readBool(const Node &n) {
  if (!n->is_boolean()) fail(n.path, "must be true or false, got " + describe(*n));
  return n->get<bool>();
}

double readNumber(const Node &n) {
  if (!n->is_number()) fail(n.path, "must be a number, got " + describe(*n));
  const double v = n->get<double>();
  if (!std::isfinite(v) || std::fabs(v) > 3.4e38)
    fail(n.path, fmt::format("must be a finite 32-bit float, got {}", v));
  return v;
}

std::uint32_t readIntegerIn(const Node &n, std::int64_t min, std::int64_t max) {
  const bool integral = n->is_number_integer() || n->is_number_unsigned() ||
                        (n->is_number_float() && std::isfinite(n->get<double>()) &&
                         n->get<double>() == std::floor(n->get<double>()));
  if (!integral) fail(n.path, "must be an integer, got " + describe(*n));
  const double v = n->get<double>(); // exact for every value in range
  if (v < double(min)) fail(n.path, fmt::format("must be ≥ {}, got {}", min, n->dump()));
  if (v > double(max)) fail(n.path, fmt::format("must be ≤ {}, got {}", max, n->dump()));
  return std::uint32_t(v);
}

glm::vec3 readVec3(const Node &n) {
  if (!n->is_array() || n->size() != 3)
    fail(n.path, "must be an array of 3 numbers, got " + describe(*n));
  return {float(readNumber(element(n, 0))), float(readNumber(element(n, 1))),
          float(readNumber(element(n, 2)))};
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
OutputPattern parsePattern(const Node &n) {
  OutputPattern p;
  p.text = readString(n);
  if (p.text.empty()) fail(n.path, "must not be empty");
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
    if (t[i] == '}')
      fail(n.path, fmt::format("unmatched '}}' at character {}; write '}}}}'", i + 1));
    if (t[i] != '{') {
      literal += t[i];
      continue;
    }
    const std::size_t close = t.find('}', i);
    if (close == std::string::npos)
      fail(n.path, fmt::format("unmatched '{{' at character {}; write '{{{{'", i + 1));
    const std::string body = t.substr(i + 1, close - i - 1);
    const std::size_t colon = body.find(':');
    const std::string name = body.substr(0, colon);
    OutputPattern::Part part{placeholderField(name), {}, 0};
    if (part.field == OutputPattern::Field::Literal)
      fail(n.path,
           fmt::format("unknown placeholder {{{}}}{}; expected {{job}}, {{index}}, "
                       "{{scene}}, {{shading}} or {{frame}}",
                       name,
                       spellingHint(name, std::array<std::string_view, 5>{"job", "index", "scene",
                                                                          "shading", "frame"})));
    if (colon != std::string::npos) {
      const std::string spec = body.substr(colon + 1);
      const bool digits = spec.size() >= 2 && spec.size() <= 3 && spec[0] == '0' &&
                          std::all_of(spec.begin() + 1, spec.end(), ::isdigit);
      const bool numeric =
          part.field == OutputPattern::Field::Frame || part.field == OutputPattern::Field::Index;
      if (!digits || !numeric || std::stoi(spec) < 1 || std::stoi(spec) > 20)
        fail(n.path, fmt::format("{{{}}}: unsupported format ':{}'; only {{frame}} and {{index}} "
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
    "name",   "comment", "scene",  "output",    "shading",   "size",        "samples",
    "linear", "camera",  "lights", "materials", "turntable", "camera_path", "frames"};
constexpr std::string_view kTurntableFields[] = {"frames", "axis", "degrees"};

std::vector<JobShading> readShadings(const Node &n) {
  std::vector<Node> names;
  if (n->is_array()) {
    if (n->empty()) fail(n.path, "must list at least one method");
    for (std::size_t i = 0; i < n->size(); ++i) names.push_back(element(n, i));
  } else {
    names.push_back(n);
  }
  std::vector<JobShading> out;
  for (const Node &e : names) {
    if (!e->is_string())
      fail(e.path, "must be a shading method (\"flat\", \"gouraud\", \"phong\") or an array of "
                   "them, got " +
                       describe(*e));
    const std::string name = e->get<std::string>();
    const std::optional<ShadingMethod> m = parseShadingMethod(name);
    if (!m)
      fail(e.path,
           fmt::format("unknown shading method '{}'; expected flat, gouraud or phong", name));
    if (std::find(out.begin(), out.end(), JobShading(m)) != out.end())
      fail(e.path, fmt::format("'{}' is listed twice", name));
    out.push_back(m);
  }
  return out;
}

glm::uvec2 readSize(const Node &n) {
  if (!n->is_array() || n->size() != 2)
    fail(n.path, "must be an array of 2 integers [width, height], got " + describe(*n));
  return {readIntegerIn(element(n, 0), 1, kMaxImageExtent),
          readIntegerIn(element(n, 1), 1, kMaxImageExtent)};
}

Turntable readTurntable(const Node &n) {
  expectObject(n);
  checkFields(n, kTurntableFields);
  Turntable t;
  const std::optional<Node> frames = member(n, "frames");
  if (!frames) fail(keyPath(n.path, "frames"), "missing; a turntable needs a frame count");
  t.frames = readIntegerIn(*frames, 1, kMaxBatchFrames);
  if (auto f = member(n, "axis")) {
    const glm::dvec3 axis(readVec3(*f));
    if (!(glm::length(axis) > 0.0)) fail(f->path, "must not be zero-length");
    t.axis = glm::vec3(axis / glm::length(axis));
  }
  if (auto f = member(n, "degrees")) t.degrees = float(readNumber(*f));
  return t;
}

// A camera object (the scene file's camera fields) kept as text. Its fields are the scene
// format's, so the scene loader checks them when the job starts (job_scene.h).
std::string readCameraFields(const Node &n) {
  expectObject(n);
  return n->dump();
}

std::vector<CameraKey> readCameraPath(const Node &n) {
  if (!n->is_array() || n->empty())
    fail(n.path, "must be an array of at least one key (camera fields), got " + describe(*n));
  std::vector<CameraKey> keys;
  for (std::size_t i = 0; i < n->size(); ++i) keys.push_back({readCameraFields(element(n, i))});
  return keys;
}

std::string readMaterialOverrides(const Node &n) {
  if (!n->is_object())
    fail(n.path,
         "must be an object mapping material names to material fields, got " + describe(*n));
  for (auto it = n->begin(); it != n->end(); ++it)
    expectObject({&it.value(), keyPath(n.path, it.key())});
  return n->dump();
}

void checkName(const Node &n, const std::string &name) {
  if (name.empty()) fail(n.path, "must not be empty");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      fail(n.path, fmt::format("'{}': names may hold only letters, digits, '_', '-' and '.' "
                               "(they become part of file names)",
                               name));
}

// Which placeholders the output must have so that every work item gets its own file.
void checkPatternCovers(const BatchJob &job, const Node &output) {
  using F = OutputPattern::Field;
  if (job.shadings.size() > 1 && !job.output.uses(F::Shading))
    fail(output.path, fmt::format("the job renders {} shading methods but the pattern has no "
                                  "{{shading}}, so they would overwrite each other",
                                  job.shadings.size()));
  if (job.frames > 1 && !job.output.uses(F::Frame))
    fail(output.path, fmt::format("the job renders {} frames but the pattern has no {{frame}}, so "
                                  "they would overwrite each other",
                                  job.frames));
}

BatchJob readJob(const Node &n, std::uint32_t index, const JobFile &file, const fs::path &source) {
  expectObject(n);
  checkFields(n, kJobFields);
  BatchJob job;
  job.index = index;
  job.fieldPath = n.path;
  if (auto f = member(n, "comment")) readString(*f);
  if (auto f = member(n, "name")) {
    job.name = readString(*f);
    checkName(*f, job.name);
  }
  job.label = job.name.empty() ? std::to_string(index) : job.name;
  const std::optional<Node> scene = member(n, "scene");
  if (!scene) fail(keyPath(n.path, "scene"), "missing; every job needs a scene file");
  const std::string scenePath = readString(*scene);
  if (scenePath.empty()) fail(scene->path, "must not be empty");
  job.scene = fs::path(scenePath).is_absolute() ? fs::path(scenePath) : file.directory / scenePath;
  const std::optional<Node> output = member(n, "output");
  if (!output) fail(keyPath(n.path, "output"), "missing; every job needs an output file pattern");
  job.output = parsePattern(*output);
  if (auto f = member(n, "shading")) job.shadings = readShadings(*f);
  if (auto f = member(n, "size")) job.size = readSize(*f);
  if (auto f = member(n, "samples")) {
    job.samples = readIntegerIn(*f, 1, 64);
    // Which powers of two a device offers is checked when the job starts.
    if ((*job.samples & (*job.samples - 1)) != 0)
      fail(f->path, fmt::format("must be a power of two (1, 2, 4, 8, ...), got {}", *job.samples));
  }
  if (auto f = member(n, "linear")) job.linear = readBool(*f);
  if (auto f = member(n, "camera")) job.cameraOverride = readCameraFields(*f);
  if (auto f = member(n, "materials")) job.materialsOverride = readMaterialOverrides(*f);
  if (auto f = member(n, "lights")) {
    // They replace the scene's whole, so the scene loader can check them now, exactly like a
    // scene file's.
    const FieldOrigin origin{"lights", f->path};
    Result<Scene> lights = parseSceneFragment(Json{{"lights", **f}}.dump(), source, {&origin, 1});
    if (!lights) throw lights.error();
    job.lightsOverride = (*f)->dump();
  }
  const std::optional<Node> turntable = member(n, "turntable");
  const std::optional<Node> path = member(n, "camera_path");
  const std::optional<Node> frames = member(n, "frames");
  if (turntable && path)
    fail(path->path, "a job has either a turntable or a camera path, not both");
  if (frames && !path)
    fail(frames->path, turntable ? "give the turntable's frames in turntable.frames"
                                 : "applies only to a camera_path");
  if (turntable) {
    job.turntable = readTurntable(*turntable);
    job.frames = job.turntable->frames;
  }
  if (path) {
    job.cameraPath = readCameraPath(*path);
    job.frames =
        frames ? readIntegerIn(*frames, 1, kMaxBatchFrames) : std::uint32_t(job.cameraPath.size());
  }
  checkPatternCovers(job, *output);
  return job;
}

JobFile readJobFile(const Json &json, const fs::path &source) {
  const Node root{&json, ""};
  if (!json.is_object()) fail("", "a job file must be a JSON object, got " + describe(json));
  checkFields(root, kFileFields);
  if (auto f = member(root, "comment")) readString(*f);
  JobFile file;
  file.path = source;
  file.directory = source.parent_path();
  const std::optional<Node> jobs = member(root, "jobs");
  if (!jobs) fail("jobs", "missing; a job file lists its renders in \"jobs\": [...]");
  if (!(*jobs)->is_array()) fail(jobs->path, "must be an array of jobs, got " + describe(**jobs));
  std::map<std::string, std::string> names; // name -> field path of the job that has it
  for (std::size_t i = 0; i < (*jobs)->size(); ++i) {
    const Node n = element(*jobs, i);
    file.jobs.push_back(readJob(n, std::uint32_t(i), file, source));
    const std::string &name = file.jobs.back().name;
    if (name.empty()) continue;
    auto [it, added] = names.emplace(name, n.path);
    if (!added)
      fail(keyPath(n.path, "name"), fmt::format("'{}' is also the name of {}", name, it->second));
  }
  return file;
}

std::string_view withoutExceptionId(std::string_view what) {
  if (!what.empty() && what[0] == '[') {
    const std::size_t end = what.find("] ");
    if (end != std::string_view::npos) what.remove_prefix(end + 2);
  }
  return what;
}

} // namespace

bool OutputPattern::uses(Field f) const {
  return std::any_of(parts.begin(), parts.end(), [f](const Part &p) { return p.field == f; });
}

Result<JobFile> parseJobFile(std::string_view text, const fs::path &source) {
  ParsePath parsePath;
  try {
    const Json json = Json::parse(
        text.begin(), text.end(),
        [&](int, Json::parse_event_t event, Json &parsed) {
          parsePath.onEvent(event, parsed);
          return true;
        },
        /*allow_exceptions=*/true, /*ignore_comments=*/true);
    return readJobFile(json, source);
  } catch (const JobFileError &e) {
    return fileError(source, e.path, e.problem);
  } catch (const Error &e) {
    return e; // already a whole message (a fragment read by the scene loader)
  } catch (const Json::parse_error &e) {
    return fileError(source, "", withoutExceptionId(e.what()));
  } catch (const Json::out_of_range &e) {
    return fileError(source, parsePath.current(),
                     fmt::format("not a finite number ({})", withoutExceptionId(e.what())));
  } catch (const std::exception &e) {
    return fileError(source, "", e.what());
  }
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
