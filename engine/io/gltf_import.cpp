#include "io/gltf_import.h"

// The import runs in four steps, each trusting what the one before checked:
//   1. the container: a .glb is split into its JSON and BIN chunks (checked here, not by
//      tinygltf, whose GLB reader refuses unknown chunks and is loose about lengths);
//   2. the JSON, against the subset of the glTF schema this importer reads: every type, index,
//      enum and byte range, and every external file read up front (only relative URIs, and none
//      in memory mode). tinygltf skips properties of the wrong type silently; this step is what
//      turns them into errors, and it is why tinygltf can never index out of range afterwards;
//   3. tinygltf parses the same JSON into its model, reading files only through callbacks that
//      serve the bytes step 2 read, and keeping images encoded (decoded later, only if used);
//   4. the conversion into sl::Scene: node hierarchy, primitives (every accessor read
//      bounds-checked), materials, textures, cameras and lights (docs/gltf.md).
// Expected failures are thrown as ImportError inside and returned as one-line sl::Error.

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <tuple>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "io/json_describe.h"
#include "io/scene_loader.h"
#include "texture/texture_image.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read with memcpy");

// ---- errors and messages -----------------------------------------------------------------------

struct ImportError {
  std::string message; // without the file name, which importBytes() prepends
};

[[noreturn]] void fail(std::string message) { throw ImportError{std::move(message)}; }

// tinygltf's and the decoders' messages may span lines; ours are one line.
std::string oneLine(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out.empty() ? "unknown error" : out;
}

// A name from the file, fit for a one-line message: control characters replaced, long names cut.
std::string nameForMessage(std::string_view name, std::size_t maxShown = 60) {
  std::string out = "'";
  for (std::size_t i = 0; i < name.size() && i < maxShown; ++i)
    out += (static_cast<unsigned char>(name[i]) < 0x20 || name[i] == 0x7f) ? '?' : name[i];
  if (name.size() > maxShown) out += "...";
  return out + "'";
}

std::string plural(std::uint64_t n, std::string_view word, std::string_view words = {}) {
  if (n == 1) return fmt::format("1 {}", word);
  return words.empty() ? fmt::format("{} {}s", n, word) : fmt::format("{} {}", n, words);
}

// ---- limits ------------------------------------------------------------------------------------

// tinygltf turns "extras" and extensions into its own values recursively; deeper JSON could
// exhaust the stack. Real files nest a handful of levels.
constexpr int kMaxJsonDepth = 64;
// tinygltf passes image sizes as int; the decoders refuse anything near this anyway.
constexpr std::uint64_t kMaxImageFileBytes = 1ull << 30;
// tinygltf stores some integers (sparse counts and offsets, texCoord) as int.
constexpr std::uint64_t kMaxInt = 0x7fffffff;

// ---- the container (.glb or .gltf) -------------------------------------------------------------

constexpr std::uint32_t kGlbMagic = 0x46546C67; // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t readU32(const std::uint8_t *p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

struct Container {
  std::string_view json;
  std::span<const std::uint8_t> bin; // the GLB BIN chunk; empty for .gltf
  bool glb = false;
};

bool isGlb(const std::uint8_t *data, std::size_t size) {
  return size >= 4 && readU32(data) == kGlbMagic;
}

Container splitGlb(const std::uint8_t *data, std::size_t size) {
  if (size < 20) fail(fmt::format("truncated GLB: {} bytes, the headers alone take 20", size));
  if (const std::uint32_t version = readU32(data + 4); version != 2)
    fail(fmt::format("GLB version {} is not supported (2 is)", version));
  const std::uint64_t length = readU32(data + 8);
  if (length > size)
    fail(fmt::format("truncated GLB: the header says {} bytes, got {}", length, size));
  if (length < 20)
    fail(fmt::format("GLB header: length {} is less than the 20 header bytes", length));
  Container c;
  c.glb = true;
  std::uint64_t offset = 12;
  for (int chunk = 0; offset + 8 <= length; ++chunk) {
    const std::uint64_t chunkLength = readU32(data + offset);
    const std::uint32_t type = readU32(data + offset + 4);
    if (chunkLength > length - offset - 8)
      fail(fmt::format("GLB chunk {}: {} bytes from byte {} run past the end ({} bytes)", chunk,
                       chunkLength, offset + 8, length));
    const std::uint8_t *bytes = data + offset + 8;
    if (chunk == 0 && type != kChunkJson) fail("GLB: the first chunk is not JSON");
    if (chunk == 0) c.json = std::string_view(reinterpret_cast<const char *>(bytes), chunkLength);
    // The spec allows one BIN chunk, second; chunks of unknown types are skipped.
    if (chunk == 1 && type == kChunkBin) c.bin = {bytes, std::size_t(chunkLength)};
    offset += 8 + chunkLength;
  }
  // Some exporters pad the JSON chunk with NULs instead of spaces.
  while (!c.json.empty() && (c.json.back() == '\0' || c.json.back() == ' '))
    c.json.remove_suffix(1);
  return c;
}

// A GLB in the exact layout tinygltf accepts: the JSON chunk padded with spaces, the BIN chunk
// (if any) padded with zeros, nothing else.
std::vector<std::uint8_t> canonicalGlb(std::string_view json, std::span<const std::uint8_t> bin) {
  auto padded = [](std::size_t n) { return (n + 3) / 4 * 4; };
  const std::size_t jsonLength = padded(json.size());
  const std::size_t binLength = padded(bin.size());
  const std::size_t total = 12 + 8 + jsonLength + (bin.empty() ? 0 : 8 + binLength);
  if (total > 0xffffffffu) fail("GLB larger than 4 GiB");
  std::vector<std::uint8_t> out(total, 0);
  auto put = [&](std::size_t at, std::uint32_t v) { std::memcpy(out.data() + at, &v, 4); };
  put(0, kGlbMagic);
  put(4, 2);
  put(8, std::uint32_t(total));
  put(12, std::uint32_t(jsonLength));
  put(16, kChunkJson);
  std::memcpy(out.data() + 20, json.data(), json.size());
  std::fill(out.begin() + 20 + json.size(), out.begin() + 20 + jsonLength, ' ');
  if (!bin.empty()) {
    put(20 + jsonLength, std::uint32_t(binLength));
    put(24 + jsonLength, kChunkBin);
    std::memcpy(out.data() + 28 + jsonLength, bin.data(), bin.size());
  }
  return out;
}

// ---- JSON values with their paths --------------------------------------------------------------

struct TooDeep {};

Json parseJson(std::string_view text) {
  try {
    return Json::parse(text.begin(), text.end(), [](int depth, Json::parse_event_t, Json &) {
      if (depth > kMaxJsonDepth) throw TooDeep{};
      return true;
    });
  } catch (const TooDeep &) {
    fail(fmt::format("JSON nested deeper than {} levels", kMaxJsonDepth));
  } catch (const Json::exception &e) {
    // "[json.exception.parse_error.101] parse error at line 3, ..." without the bracket.
    std::string_view what = e.what();
    if (const std::size_t end = what.find("] "); what.rfind("[json", 0) == 0 && end != what.npos)
      what.remove_prefix(end + 2);
    fail("invalid JSON: " + oneLine(what));
  }
}

std::string describe(const Json &j) { return describeJson(j); }

bool isPlainKey(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// A JSON value and where it is, e.g. "meshes[0].primitives[1].attributes.POSITION".
struct Field {
  const Json *json = nullptr; // null when the member is absent
  std::string path;
  explicit operator bool() const { return json != nullptr; }
  const Json &operator*() const { return *json; }
  const Json *operator->() const { return json; }
};

Field member(const Field &object, std::string_view key) {
  std::string path = isPlainKey(key) ? (object.path.empty() ? std::string(key)
                                                            : object.path + "." + std::string(key))
                                     : fmt::format("{}[{}]", object.path, nameForMessage(key));
  const auto it = object->find(std::string(key));
  return {it == object->end() ? nullptr : &*it, std::move(path)};
}

Field element(const Field &array, std::size_t index) {
  return {&(*array)[index], fmt::format("{}[{}]", array.path, index)};
}

[[noreturn]] void failAt(const Field &f, std::string_view problem) {
  fail(fmt::format("{}: {}", f.path, problem));
}

void expectObject(const Field &f) {
  if (!f->is_object()) failAt(f, "must be an object, got " + describe(*f));
}

void expectArray(const Field &f) {
  if (!f->is_array()) failAt(f, "must be an array, got " + describe(*f));
}

Field required(const Field &object, std::string_view key) {
  Field f = member(object, key);
  if (!f) failAt(f, "is required");
  return f;
}

std::uint64_t readUnsigned(const Field &f, std::uint64_t min, std::uint64_t max) {
  if (f->is_number_integer() && !f->is_number_unsigned())
    failAt(f, fmt::format("must be ≥ {}, got {}", min, f->get<std::int64_t>()));
  if (!f->is_number_unsigned()) failAt(f, "must be an integer, got " + describe(*f));
  const std::uint64_t v = f->get<std::uint64_t>();
  if (v < min) failAt(f, fmt::format("must be ≥ {}, got {}", min, v));
  if (v > max) failAt(f, fmt::format("must be ≤ {}, got {}", max, v));
  return v;
}

// Numbers end up in floats: they must stay finite when narrowed.
double readNumber(const Field &f, double min = -FLT_MAX, double max = FLT_MAX) {
  if (!f->is_number()) failAt(f, "must be a number, got " + describe(*f));
  const double v = f->get<double>();
  if (!std::isfinite(v)) failAt(f, fmt::format("must be a finite number, got {}", v));
  if (v < min) failAt(f, fmt::format("must be ≥ {}, got {}", min, v));
  if (v > max) failAt(f, fmt::format("must be ≤ {}, got {}", max, v));
  return v;
}

std::optional<std::uint64_t> optUnsigned(const Field &o, std::string_view key, std::uint64_t min,
                                         std::uint64_t max) {
  const Field f = member(o, key);
  if (!f) return std::nullopt;
  return readUnsigned(f, min, max);
}

std::optional<double> optNumber(const Field &o, std::string_view key, double min = -FLT_MAX,
                                double max = FLT_MAX) {
  const Field f = member(o, key);
  if (!f) return std::nullopt;
  return readNumber(f, min, max);
}

// An index into the root array `array` (which has `count` elements).
std::uint64_t readIndex(const Field &f, std::size_t count, std::string_view array) {
  const std::uint64_t v = readUnsigned(f, 0, kMaxInt);
  if (v >= count)
    failAt(f, fmt::format("index {} out of range ({} has {})", v, array, plural(count, "element")));
  return v;
}

std::optional<std::uint64_t> optIndex(const Field &o, std::string_view key, std::size_t count,
                                      std::string_view array) {
  const Field f = member(o, key);
  if (!f) return std::nullopt;
  return readIndex(f, count, array);
}

void optString(const Field &o, std::string_view key) {
  if (const Field f = member(o, key); f && !f->is_string())
    failAt(f, "must be a string, got " + describe(*f));
}

void optBool(const Field &o, std::string_view key) {
  if (const Field f = member(o, key); f && !f->is_boolean())
    failAt(f, "must be true or false, got " + describe(*f));
}

void optStringEnum(const Field &o, std::string_view key, std::span<const std::string_view> allowed,
                   bool isRequired = false) {
  const Field f = isRequired ? required(o, key) : member(o, key);
  if (!f) return;
  if (f->is_string()) {
    const std::string &s = f->get_ref<const std::string &>();
    if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return;
  }
  std::string list;
  for (std::string_view a : allowed) list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  failAt(f, fmt::format("must be one of {}, got {}", list, describe(*f)));
}

void optIntEnum(const Field &o, std::string_view key, std::span<const std::uint64_t> allowed,
                bool isRequired = false) {
  const Field f = isRequired ? required(o, key) : member(o, key);
  if (!f) return;
  const std::uint64_t v = readUnsigned(f, 0, UINT64_MAX);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return;
  std::string list;
  for (std::uint64_t a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
  failAt(f, fmt::format("must be one of {}, got {}", list, v));
}

// A number array of `minLength`..`maxLength` elements, each in [min, max].
void optNumbers(const Field &o, std::string_view key, std::size_t minLength, std::size_t maxLength,
                double min = -FLT_MAX, double max = FLT_MAX) {
  const Field f = member(o, key);
  if (!f) return;
  expectArray(f);
  if (f->size() < minLength || f->size() > maxLength)
    failAt(f, minLength == maxLength
                  ? fmt::format("must have {}, got {}", plural(minLength, "number"), f->size())
                  : fmt::format("must have {} to {} numbers, got {}", minLength, maxLength,
                                f->size()));
  for (std::size_t i = 0; i < f->size(); ++i) readNumber(element(f, i), min, max);
}

// An array of distinct indices into `array`.
std::vector<std::uint64_t> optIndices(const Field &o, std::string_view key, std::size_t count,
                                      std::string_view array) {
  const Field f = member(o, key);
  if (!f) return {};
  expectArray(f);
  if (f->empty()) failAt(f, "must not be empty");
  std::vector<std::uint64_t> out;
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < f->size(); ++i) {
    const std::uint64_t v = readIndex(element(f, i), count, array);
    if (!seen.insert(v).second) failAt(f, fmt::format("lists {}[{}] twice", array, v));
    out.push_back(v);
  }
  return out;
}

// The properties every glTF object may have: name, extensions (an object of objects), extras.
void checkCommon(const Field &o) {
  optString(o, "name");
  if (const Field ext = member(o, "extensions")) {
    expectObject(ext);
    for (auto it = ext->begin(); it != ext->end(); ++it) expectObject(member(ext, it.key()));
  }
}

// ---- the schema subset -------------------------------------------------------------------------

// Sizes of the root arrays, for index checks.
struct Counts {
  std::size_t accessors = 0, animations = 0, bufferViews = 0, buffers = 0, cameras = 0, images = 0,
              materials = 0, meshes = 0, nodes = 0, samplers = 0, scenes = 0, skins = 0,
              textures = 0, lights = 0;
};

constexpr std::uint64_t kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
                        kUnsignedInt = 5125, kFloat = 5126;
constexpr std::uint64_t kComponentTypes[] = {kByte,          kUnsignedByte, kShort,
                                             kUnsignedShort, kUnsignedInt,  kFloat};
constexpr std::uint64_t kIndexTypes[] = {kUnsignedByte, kUnsignedShort, kUnsignedInt};
constexpr std::string_view kAccessorTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                               "MAT2",   "MAT3", "MAT4"};

// Extensions this importer reads; a file that requires any other is refused (glTF 2.0, 3.12).
constexpr std::string_view kSupportedExtensions[] = {
    "KHR_texture_transform", "KHR_materials_specular", "KHR_materials_emissive_strength",
    "KHR_lights_punctual"};

std::uint64_t componentBytes(std::uint64_t componentType) {
  switch (componentType) {
  case kByte:
  case kUnsignedByte:
    return 1;
  case kShort:
  case kUnsignedShort:
    return 2;
  default:
    return 4;
  }
}

// What the checks learn that later steps need.
struct Plan {
  Counts counts;
  std::vector<std::uint64_t> bufferLengths;
  std::vector<bool> usedImages; // used by some material's base colour texture
};

void checkAsset(const Field &root) {
  const Field asset = required(root, "asset");
  expectObject(asset);
  checkCommon(asset);
  const Field version = required(asset, "version");
  if (!version->is_string()) failAt(version, "must be a string, got " + describe(*version));
  if (version->get_ref<const std::string &>().rfind("2.", 0) != 0)
    failAt(version, fmt::format("glTF {} is not supported (2.x is)",
                                nameForMessage(version->get_ref<const std::string &>())));
  if (const Field min = member(asset, "minVersion")) {
    if (!min->is_string() || *min != "2.0")
      failAt(min, fmt::format("this importer reads glTF 2.0, the file needs {}", describe(*min)));
  }
  optString(asset, "generator");
  optString(asset, "copyright");
}

void checkExtensionLists(const Field &root) {
  for (std::string_view key : {"extensionsUsed", "extensionsRequired"}) {
    const Field list = member(root, key);
    if (!list) continue;
    expectArray(list);
    for (std::size_t i = 0; i < list->size(); ++i) {
      const Field e = element(list, i);
      if (!e->is_string()) failAt(e, "must be a string, got " + describe(*e));
      const std::string &name = e->get_ref<const std::string &>();
      if (key == "extensionsRequired" &&
          std::find(std::begin(kSupportedExtensions), std::end(kSupportedExtensions), name) ==
              std::end(kSupportedExtensions))
        failAt(e, fmt::format("the file requires extension {}, which is not supported",
                              nameForMessage(name)));
    }
  }
}

// Calls check(element) for each element of the root array `key`, which must hold objects.
template <class Check> void forEachObject(const Field &root, std::string_view key, Check check) {
  const Field array = member(root, key);
  if (!array) return;
  expectArray(array);
  for (std::size_t i = 0; i < array->size(); ++i) {
    const Field e = element(array, i);
    expectObject(e);
    checkCommon(e);
    check(e, i);
  }
}

// "data:" URIs tinygltf decodes: base64 with one of these media types.
constexpr std::string_view kDataUriPrefixes[] = {"data:application/octet-stream;base64,",
                                                 "data:application/gltf-buffer;base64,",
                                                 "data:image/jpeg;base64,",
                                                 "data:image/png;base64,",
                                                 "data:image/bmp;base64,",
                                                 "data:image/gif;base64,",
                                                 "data:text/plain;base64,"};

bool startsWithNoCase(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), s.begin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

// The decoded size of strict base64 (tinygltf stops at the first other character, so only
// strict base64 decodes the same in both places), or nullopt.
std::optional<std::uint64_t> base64Size(std::string_view s) {
  std::size_t n = 0;
  while (n < s.size() &&
         (std::isalnum(static_cast<unsigned char>(s[n])) || s[n] == '+' || s[n] == '/'))
    ++n;
  const std::size_t padding = s.size() - n;
  if (padding > 2 || s.find_first_not_of('=', n) != s.npos || n % 4 == 1) return std::nullopt;
  if (padding > 0 && (n + padding) % 4 != 0) return std::nullopt;
  return std::uint64_t(n / 4 * 3 + (n % 4 == 0 ? 0 : n % 4 - 1));
}

// Checks a "data:" URI and returns its decoded size; nullopt for other URIs.
std::optional<std::uint64_t> dataUriSize(const Field &uri) {
  const std::string &s = uri->get_ref<const std::string &>();
  if (!startsWithNoCase(s, "data:")) return std::nullopt;
  for (std::string_view prefix : kDataUriPrefixes)
    if (s.rfind(prefix, 0) == 0) {
      if (auto n = base64Size(std::string_view(s).substr(prefix.size()))) return n;
      failAt(uri, "the data URI's payload is not valid base64");
    }
  failAt(uri, fmt::format("unsupported data URI {} (base64 with a media type of "
                          "application/octet-stream, application/gltf-buffer or an image)",
                          nameForMessage(s.substr(0, s.find(',')))));
}

void checkBuffer(const Field &b, std::size_t index, const Container &c, Plan &plan) {
  const std::uint64_t length = readUnsigned(required(b, "byteLength"), 1, UINT64_MAX);
  plan.bufferLengths.push_back(length);
  const Field uri = member(b, "uri");
  if (!uri) {
    if (!c.glb) failAt(member(b, "uri"), "is required (a .gltf has no binary chunk)");
    if (index != 0) failAt(uri, "is required (only buffer 0 may refer to the GLB binary chunk)");
    if (c.bin.empty()) failAt(b, "refers to the GLB binary chunk, which the file lacks");
    if (length > c.bin.size())
      failAt(b, fmt::format("byteLength {} exceeds the GLB binary chunk ({} bytes)", length,
                            c.bin.size()));
    return;
  }
  if (!uri->is_string()) failAt(uri, "must be a string, got " + describe(*uri));
  if (const auto size = dataUriSize(uri); size && *size != length)
    failAt(uri,
           fmt::format("the data URI holds {}, byteLength says {}", plural(*size, "byte"), length));
}

void checkBufferView(const Field &v, const Counts &counts, const Plan &plan) {
  const std::uint64_t buffer = readIndex(required(v, "buffer"), counts.buffers, "buffers");
  const std::uint64_t offset = optUnsigned(v, "byteOffset", 0, UINT64_MAX).value_or(0);
  const std::uint64_t length = readUnsigned(required(v, "byteLength"), 1, UINT64_MAX);
  if (const auto stride = optUnsigned(v, "byteStride", 4, 252); stride && *stride % 4 != 0)
    failAt(member(v, "byteStride"), fmt::format("must be a multiple of 4, got {}", *stride));
  optIntEnum(v, "target", std::array<std::uint64_t, 2>{34962, 34963});
  const std::uint64_t available = plan.bufferLengths[buffer];
  if (offset > available || length > available - offset)
    failAt(v, fmt::format("bytes {}..{} are out of range of buffer {} ({})", offset,
                          offset + std::min(length, UINT64_MAX - offset), buffer,
                          plural(available, "byte")));
}

void checkSparse(const Field &s, const Counts &counts, std::uint64_t count) {
  expectObject(s);
  checkCommon(s);
  const std::uint64_t n = readUnsigned(required(s, "count"), 1, kMaxInt);
  if (n > count)
    failAt(member(s, "count"), fmt::format("{} exceeds the accessor's count {}", n, count));
  const Field indices = required(s, "indices");
  expectObject(indices);
  checkCommon(indices);
  readIndex(required(indices, "bufferView"), counts.bufferViews, "bufferViews");
  optUnsigned(indices, "byteOffset", 0, kMaxInt);
  optIntEnum(indices, "componentType", kIndexTypes, true);
  const Field values = required(s, "values");
  expectObject(values);
  checkCommon(values);
  readIndex(required(values, "bufferView"), counts.bufferViews, "bufferViews");
  optUnsigned(values, "byteOffset", 0, kMaxInt);
}

void checkAccessor(const Field &a, const Counts &counts) {
  optIndex(a, "bufferView", counts.bufferViews, "bufferViews");
  optUnsigned(a, "byteOffset", 0, UINT64_MAX);
  optIntEnum(a, "componentType", kComponentTypes, true);
  optBool(a, "normalized");
  const std::uint64_t count = readUnsigned(required(a, "count"), 1, UINT64_MAX);
  optStringEnum(a, "type", kAccessorTypes, true);
  optNumbers(a, "max", 1, 16, -DBL_MAX, DBL_MAX);
  optNumbers(a, "min", 1, 16, -DBL_MAX, DBL_MAX);
  if (const Field s = member(a, "sparse")) checkSparse(s, counts, count);
}

// An attribute's accessor must be of one of the types the spec allows for it (3.7.2.1).
void checkAttributeType(const Field &attribute, const Json &accessor, std::string_view name) {
  const std::string &type = accessor.at("type").get_ref<const std::string &>();
  const std::uint64_t component = accessor.at("componentType").get<std::uint64_t>();
  auto expect = [&](bool ok, std::string_view what) {
    if (!ok)
      failAt(attribute, fmt::format("{} must be {}, accessor {} is {} of component type {}", name,
                                    what, attribute->get<std::uint64_t>(), type, component));
  };
  if (name == "POSITION" || name == "NORMAL")
    expect(type == "VEC3" && component == kFloat, "VEC3 of floats (5126)");
  if (name.rfind("TEXCOORD_", 0) == 0)
    expect(type == "VEC2" && component != kUnsignedInt,
           "VEC2 of floats or (normalized) bytes or shorts");
}

void checkPrimitive(const Field &p, const Field &root, const Counts &counts) {
  const Field attributes = required(p, "attributes");
  expectObject(attributes);
  static const Json kNone = Json::array();
  const Json &accessors = root->contains("accessors") ? root->at("accessors") : kNone;
  std::optional<std::uint64_t> vertexCount;
  std::string firstName;
  for (auto it = attributes->begin(); it != attributes->end(); ++it) {
    const Field a = member(attributes, it.key());
    const Json &accessor = accessors.at(readIndex(a, counts.accessors, "accessors"));
    checkAttributeType(a, accessor, it.key());
    const std::uint64_t n = accessor.at("count").get<std::uint64_t>();
    if (vertexCount && n != *vertexCount)
      failAt(a, fmt::format("accessor {} has {}, the {} accessor {}", a->get<std::uint64_t>(),
                            plural(n, "element"), firstName, *vertexCount));
    if (!vertexCount) vertexCount = n, firstName = it.key();
  }
  if (const auto i = optIndex(p, "indices", counts.accessors, "accessors")) {
    const Json &accessor = accessors.at(*i);
    if (accessor.at("type") != "SCALAR" ||
        std::find(std::begin(kIndexTypes), std::end(kIndexTypes),
                  accessor.at("componentType").get<std::uint64_t>()) == std::end(kIndexTypes))
      failAt(member(p, "indices"), fmt::format("accessor {} must be SCALAR of unsigned bytes, "
                                               "shorts or ints (5121, 5123, 5125)",
                                               *i));
    if (accessor.value("normalized", false))
      failAt(member(p, "indices"), fmt::format("accessor {} must not be normalized", *i));
  }
  optIndex(p, "material", counts.materials, "materials");
  optIntEnum(p, "mode", std::array<std::uint64_t, 7>{0, 1, 2, 3, 4, 5, 6});
  if (const Field targets = member(p, "targets")) {
    expectArray(targets);
    for (std::size_t t = 0; t < targets->size(); ++t) {
      const Field target = element(targets, t);
      expectObject(target);
      for (auto it = target->begin(); it != target->end(); ++it)
        readIndex(member(target, it.key()), counts.accessors, "accessors");
    }
  }
}

void checkMesh(const Field &m, const Field &root, const Counts &counts) {
  const Field primitives = required(m, "primitives");
  expectArray(primitives);
  if (primitives->empty()) failAt(primitives, "must not be empty");
  for (std::size_t i = 0; i < primitives->size(); ++i) {
    const Field p = element(primitives, i);
    expectObject(p);
    checkCommon(p);
    checkPrimitive(p, root, counts);
  }
  optNumbers(m, "weights", 0, SIZE_MAX);
}

void checkTextureInfo(const Field &o, std::string_view key, const Counts &counts) {
  const Field info = member(o, key);
  if (!info) return;
  expectObject(info);
  checkCommon(info);
  optUnsigned(info, "texCoord", 0, kMaxInt);
  optNumber(info, "scale");
  optNumber(info, "strength", 0.0, 1.0);
  readIndex(required(info, "index"), counts.textures, "textures");
  const Field ext = member(info, "extensions");
  if (const Field t = ext ? member(ext, "KHR_texture_transform") : Field{}) {
    optNumbers(t, "offset", 2, 2);
    optNumber(t, "rotation");
    optNumbers(t, "scale", 2, 2);
    optUnsigned(t, "texCoord", 0, kMaxInt);
  }
}

void checkMaterial(const Field &m, const Counts &counts) {
  if (const Field pbr = member(m, "pbrMetallicRoughness")) {
    expectObject(pbr);
    checkCommon(pbr);
    optNumbers(pbr, "baseColorFactor", 4, 4, 0.0, 1.0);
    optNumber(pbr, "metallicFactor", 0.0, 1.0);
    optNumber(pbr, "roughnessFactor", 0.0, 1.0);
    checkTextureInfo(pbr, "baseColorTexture", counts);
    checkTextureInfo(pbr, "metallicRoughnessTexture", counts);
  }
  checkTextureInfo(m, "normalTexture", counts);
  checkTextureInfo(m, "occlusionTexture", counts);
  checkTextureInfo(m, "emissiveTexture", counts);
  optNumbers(m, "emissiveFactor", 3, 3, 0.0, 1.0);
  optStringEnum(m, "alphaMode", std::array<std::string_view, 3>{"OPAQUE", "MASK", "BLEND"});
  optNumber(m, "alphaCutoff", 0.0);
  optBool(m, "doubleSided");
  const Field ext = member(m, "extensions");
  if (!ext) return;
  if (const Field s = member(ext, "KHR_materials_specular")) {
    optNumber(s, "specularFactor", 0.0, 1.0);
    optNumbers(s, "specularColorFactor", 3, 3, 0.0);
    checkTextureInfo(s, "specularTexture", counts);
    checkTextureInfo(s, "specularColorTexture", counts);
  }
  if (const Field e = member(ext, "KHR_materials_emissive_strength"))
    optNumber(e, "emissiveStrength", 0.0);
}

void checkNode(const Field &n, const Counts &counts) {
  optIndex(n, "camera", counts.cameras, "cameras");
  optIndex(n, "mesh", counts.meshes, "meshes");
  optIndex(n, "skin", counts.skins, "skins");
  optIndices(n, "children", counts.nodes, "nodes");
  optNumbers(n, "matrix", 16, 16, -DBL_MAX, DBL_MAX);
  optNumbers(n, "translation", 3, 3, -DBL_MAX, DBL_MAX);
  optNumbers(n, "rotation", 4, 4, -1.0, 1.0);
  optNumbers(n, "scale", 3, 3, -DBL_MAX, DBL_MAX);
  optNumbers(n, "weights", 0, SIZE_MAX);
  if (const Field matrix = member(n, "matrix")) {
    if (member(n, "translation") || member(n, "rotation") || member(n, "scale"))
      failAt(n, "has both a matrix and translation/rotation/scale");
    // Column-major: elements 3, 7, 11, 15 are the bottom row, (0, 0, 0, 1) for the affine
    // transforms glTF allows (a matrix must decompose into translation, rotation, scale).
    const Json &m = *matrix;
    if (std::fabs(m[3].get<double>()) > 1e-6 || std::fabs(m[7].get<double>()) > 1e-6 ||
        std::fabs(m[11].get<double>()) > 1e-6 || std::fabs(m[15].get<double>() - 1.0) > 1e-6)
      failAt(matrix, "must be affine: its bottom row (elements 3, 7, 11, 15) must be 0, 0, 0, 1");
  }
  const Field ext = member(n, "extensions");
  if (const Field light = ext ? member(ext, "KHR_lights_punctual") : Field{})
    readIndex(required(light, "light"), counts.lights, "KHR_lights_punctual lights");
}

void checkCamera(const Field &c) {
  constexpr std::string_view kTypes[] = {"perspective", "orthographic"};
  optStringEnum(c, "type", kTypes, true);
  const bool perspective = c->at("type") == "perspective";
  const Field p = required(c, perspective ? "perspective" : "orthographic");
  expectObject(p);
  checkCommon(p);
  double znear, zfar = 0.0;
  if (perspective) {
    const double yfov = readNumber(required(p, "yfov"));
    if (!(yfov > 0.0 && yfov < std::numbers::pi))
      failAt(member(p, "yfov"), fmt::format("must be in (0, π) radians, got {}", yfov));
    znear = readNumber(required(p, "znear"), 0.0);
    if (!(float(znear) > 0.0f)) failAt(member(p, "znear"), "must be > 0 (in 32-bit float)");
    optNumber(p, "aspectRatio", 0.0);
    zfar = optNumber(p, "zfar", 0.0).value_or(DBL_MAX);
  } else {
    for (std::string_view key : {"xmag", "ymag"})
      if (readNumber(required(p, key)) == 0.0) failAt(member(p, key), "must not be 0");
    znear = readNumber(required(p, "znear"), 0.0);
    zfar = readNumber(required(p, "zfar"), 0.0);
  }
  if (!(float(zfar) > float(znear)))
    failAt(member(p, "zfar"), fmt::format("must be > znear ({}), got {}", znear, zfar));
}

void checkImage(const Field &i, const Counts &counts) {
  const Field uri = member(i, "uri");
  const Field view = member(i, "bufferView");
  if (bool(uri) == bool(view)) failAt(i, "must have exactly one of uri and bufferView");
  if (view) readIndex(view, counts.bufferViews, "bufferViews");
  optString(i, "mimeType");
  if (uri && !uri->is_string()) failAt(uri, "must be a string, got " + describe(*uri));
  if (uri) dataUriSize(uri);
}

void checkSampler(const Field &s) {
  optIntEnum(s, "magFilter", std::array<std::uint64_t, 2>{9728, 9729});
  optIntEnum(s, "minFilter", std::array<std::uint64_t, 6>{9728, 9729, 9984, 9985, 9986, 9987});
  optIntEnum(s, "wrapS", std::array<std::uint64_t, 3>{33071, 33648, 10497});
  optIntEnum(s, "wrapT", std::array<std::uint64_t, 3>{33071, 33648, 10497});
}

void checkLight(const Field &l) {
  constexpr std::string_view kTypes[] = {"directional", "point", "spot"};
  optStringEnum(l, "type", kTypes, true);
  optNumbers(l, "color", 3, 3, 0.0);
  optNumber(l, "intensity", 0.0);
  if (const auto range = optNumber(l, "range", 0.0); range && *range == 0.0)
    failAt(member(l, "range"), "must be > 0");
  if (l->at("type") != "spot") return;
  const Field spot = required(l, "spot");
  expectObject(spot);
  checkCommon(spot);
  const double inner = optNumber(spot, "innerConeAngle", 0.0, std::numbers::pi / 2).value_or(0.0);
  const double outer =
      optNumber(spot, "outerConeAngle", 0.0, std::numbers::pi / 2).value_or(std::numbers::pi / 4);
  if (!(outer > inner))
    failAt(spot, fmt::format("outerConeAngle ({}) must be > innerConeAngle ({})", outer, inner));
}

// KHR_lights_punctual's light list, whose size node references are checked against.
Field lightList(const Field &root) {
  const Field ext = member(root, "extensions");
  const Field khr = ext ? member(ext, "KHR_lights_punctual") : Field{};
  if (!khr) return {};
  const Field lights = required(khr, "lights");
  expectArray(lights);
  return lights;
}

void checkSkinsAndAnimations(const Field &root, const Counts &counts) {
  forEachObject(root, "skins", [&](const Field &s, std::size_t) {
    optIndex(s, "inverseBindMatrices", counts.accessors, "accessors");
    optIndex(s, "skeleton", counts.nodes, "nodes");
    required(s, "joints");
    optIndices(s, "joints", counts.nodes, "nodes");
  });
  forEachObject(root, "animations", [&](const Field &a, std::size_t) {
    const Field samplers = required(a, "samplers");
    expectArray(samplers);
    for (std::size_t i = 0; i < samplers->size(); ++i) {
      const Field s = element(samplers, i);
      expectObject(s);
      readIndex(required(s, "input"), counts.accessors, "accessors");
      readIndex(required(s, "output"), counts.accessors, "accessors");
      optStringEnum(s, "interpolation",
                    std::array<std::string_view, 3>{"LINEAR", "STEP", "CUBICSPLINE"});
    }
    const Field channels = required(a, "channels");
    expectArray(channels);
    for (std::size_t i = 0; i < channels->size(); ++i) {
      const Field ch = element(channels, i);
      expectObject(ch);
      readIndex(required(ch, "sampler"), samplers->size(), "the animation's samplers");
      const Field target = required(ch, "target");
      expectObject(target);
      optIndex(target, "node", counts.nodes, "nodes");
      optString(target, "path");
    }
  });
}

Counts countRootArrays(const Field &root) {
  auto size = [&](std::string_view key) -> std::size_t {
    const Field f = member(root, key);
    if (!f) return 0;
    expectArray(f);
    return f->size();
  };
  Counts c;
  c.accessors = size("accessors"), c.animations = size("animations");
  c.bufferViews = size("bufferViews"), c.buffers = size("buffers"), c.cameras = size("cameras");
  c.images = size("images"), c.materials = size("materials"), c.meshes = size("meshes");
  c.nodes = size("nodes"), c.samplers = size("samplers"), c.scenes = size("scenes");
  c.skins = size("skins"), c.textures = size("textures");
  if (const Field lights = lightList(root)) c.lights = lights->size();
  return c;
}

// Marks the images that some material's baseColorTexture uses: only those are read and decoded.
void markUsedImages(const Field &root, Plan &plan) {
  plan.usedImages.assign(plan.counts.images, false);
  forEachObject(root, "materials", [&](const Field &m, std::size_t) {
    const Field pbr = member(m, "pbrMetallicRoughness");
    const Field info = pbr ? member(pbr, "baseColorTexture") : Field{};
    if (!info) return;
    const Json &texture = root->at("textures").at(info->at("index").get<std::size_t>());
    if (texture.contains("source"))
      plan.usedImages.at(texture.at("source").get<std::size_t>()) = true;
  });
}

Plan checkSchema(const Json &json, const Container &c) {
  const Field root{&json, ""};
  if (!json.is_object()) fail("the JSON must be an object, got " + describe(json));
  Plan plan;
  checkCommon(root);
  plan.counts = countRootArrays(root);
  const Counts &n = plan.counts;
  checkAsset(root);
  checkExtensionLists(root);
  optIndex(root, "scene", n.scenes, "scenes");
  forEachObject(root, "buffers",
                [&](const Field &b, std::size_t i) { checkBuffer(b, i, c, plan); });
  forEachObject(root, "bufferViews",
                [&](const Field &v, std::size_t) { checkBufferView(v, n, plan); });
  forEachObject(root, "accessors", [&](const Field &a, std::size_t) { checkAccessor(a, n); });
  forEachObject(root, "images", [&](const Field &i, std::size_t) { checkImage(i, n); });
  forEachObject(root, "samplers", [&](const Field &s, std::size_t) { checkSampler(s); });
  forEachObject(root, "textures", [&](const Field &t, std::size_t) {
    optIndex(t, "sampler", n.samplers, "samplers");
    optIndex(t, "source", n.images, "images");
  });
  forEachObject(root, "materials", [&](const Field &m, std::size_t) { checkMaterial(m, n); });
  forEachObject(root, "meshes", [&](const Field &m, std::size_t) { checkMesh(m, root, n); });
  forEachObject(root, "cameras", [&](const Field &cam, std::size_t) { checkCamera(cam); });
  if (const Field lights = lightList(root))
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const Field l = element(lights, i);
      expectObject(l);
      checkCommon(l);
      checkLight(l);
    }
  forEachObject(root, "nodes", [&](const Field &node, std::size_t) { checkNode(node, n); });
  forEachObject(root, "scenes",
                [&](const Field &s, std::size_t) { optIndices(s, "nodes", n.nodes, "nodes"); });
  checkSkinsAndAnimations(root, n);
  markUsedImages(root, plan);
  return plan;
}

// ---- external files ----------------------------------------------------------------------------

// How the importer is fed: a file on disk, or bytes in memory (no file access at all).
struct Source {
  std::string name; // the file, in messages
  fs::path baseDir; // relative URIs resolve against it
  bool allowFiles = true;
};

// RFC 3986 percent-decoding, for the file the URI names.
std::string percentDecode(std::string_view uri) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += char(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The string tinygltf asks its file callbacks for: its own URI decoding ('+' becomes a space,
// "%XX" a byte, invalid hex digits 0), joined to an empty base folder. Only used as a key.
std::string tinygltfPath(std::string_view uri) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      out += char(hex(uri[i + 1]) << 4 | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// A relative reference without a scheme ("textures/a.png"), as glTF allows besides data URIs.
bool isRelativePath(std::string_view uri) {
  if (uri.empty() || uri[0] == '/' || uri[0] == '\\') return false;
  const std::size_t colon = uri.find(':');
  return colon == uri.npos || uri.find_first_of("/?#") < colon;
}

// The bytes of every external file the import needs, keyed by tinygltfPath(uri).
using FileMap = std::map<std::string, std::vector<unsigned char>>;

// A buffer must have exactly its byteLength; an image at most kMaxImageFileBytes.
std::vector<unsigned char> readFile(const fs::path &path, const Field &uri,
                                    std::optional<std::uint64_t> expectedSize) {
  // The URI may hold control characters; the message must stay one line.
  const std::string shown = nameForMessage(path.string(), 1000);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    failAt(uri, fmt::format("cannot open {}: {}", shown, ec ? ec.message() : "no such file"));
  if (!fs::is_regular_file(status)) failAt(uri, fmt::format("{} is not a file", shown));
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) failAt(uri, fmt::format("cannot open {}: {}", shown, ec.message()));
  if (expectedSize && size != *expectedSize)
    failAt(uri, fmt::format("{} has {}, byteLength says {}", shown, plural(size, "byte"),
                            *expectedSize));
  if (size == 0 || (!expectedSize && size > kMaxImageFileBytes))
    failAt(uri, fmt::format("{} has {}", shown, plural(size, "byte")));
  std::vector<unsigned char> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char *>(bytes.data()), std::streamsize(size)))
    failAt(uri, fmt::format("cannot read {}: {}", shown, std::strerror(errno)));
  return bytes;
}

// Reads the external buffers and the external images materials use. Unused external images get a
// one-byte placeholder so that tinygltf neither reads nor warns about them; they are never
// decoded. Returns the names of images for messages and TextureImage::name.
FileMap readExternalFiles(const Json &json, const Source &source, const Plan &plan,
                          std::vector<std::string> &imageNames) {
  FileMap files;
  const Field root{&json, ""};
  auto external = [&](const Field &o) -> std::optional<std::string> {
    const Field uri = member(o, "uri");
    if (!uri || dataUriSize(uri)) return std::nullopt;
    const std::string &s = uri->get_ref<const std::string &>();
    if (!source.allowFiles)
      failAt(uri, fmt::format("{} is a relative URI, which a model in memory cannot use",
                              nameForMessage(s)));
    if (!isRelativePath(s))
      failAt(uri, fmt::format("{} is not a relative file URI", nameForMessage(s)));
    return s;
  };
  forEachObject(root, "buffers", [&](const Field &b, std::size_t i) {
    if (const auto uri = external(b))
      files[tinygltfPath(*uri)] =
          readFile(source.baseDir / percentDecode(*uri), member(b, "uri"), plan.bufferLengths[i]);
  });
  imageNames.assign(plan.counts.images, std::string());
  forEachObject(root, "images", [&](const Field &image, std::size_t i) {
    imageNames[i] = fmt::format("{} image {}", source.name, i);
    const auto uri = external(image);
    if (!uri) return;
    const fs::path path = source.baseDir / percentDecode(*uri);
    imageNames[i] = path.string();
    std::vector<unsigned char> &bytes = files[tinygltfPath(*uri)];
    if (plan.usedImages[i] && bytes.size() <= 1)
      bytes = readFile(path, member(image, "uri"), std::nullopt);
    if (bytes.empty()) bytes.push_back(0);
  });
  return files;
}

// ---- tinygltf ----------------------------------------------------------------------------------

struct LoaderContext {
  const FileMap *files;
  const std::vector<bool> *usedImages;
};

const std::vector<unsigned char> *findFile(const std::string &path, void *user) {
  const FileMap &files = *static_cast<LoaderContext *>(user)->files;
  // tinygltf also tries "./" + the path; the same file here.
  auto it = files.find(path.rfind("./", 0) == 0 ? path.substr(2) : path);
  return it == files.end() ? nullptr : &it->second;
}

bool fileExists(const std::string &path, void *user) { return findFile(path, user) != nullptr; }

std::string expandFilePath(const std::string &path, void *) { return path; }

bool readWholeFile(std::vector<unsigned char> *out, std::string *err, const std::string &path,
                   void *user) {
  const std::vector<unsigned char> *bytes = findFile(path, user);
  if (!bytes) {
    if (err) *err += "not read: " + path;
    return false;
  }
  *out = *bytes;
  return true;
}

bool writeWholeFile(std::string *err, const std::string &, const std::vector<unsigned char> &,
                    void *) {
  if (err) *err += "the importer writes no files";
  return false;
}

// Keeps the encoded bytes of used images (decoded later by decodeTextureImage), so tinygltf's own
// stb decoder is never used.
bool keepEncodedImage(tinygltf::Image *image, const int index, std::string *, std::string *, int,
                      int, const unsigned char *bytes, int size, void *user) {
  const std::vector<bool> &used = *static_cast<LoaderContext *>(user)->usedImages;
  if (index >= 0 && std::size_t(index) < used.size() && used[std::size_t(index)] && size > 0)
    image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

tinygltf::Model loadTinygltf(const Container &c, const FileMap &files, const Plan &plan,
                             std::vector<std::string> &warnings) {
  LoaderContext context{&files, &plan.usedImages};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keepEncodedImage, &context);
  loader.SetFsCallbacks({fileExists, expandFilePath, readWholeFile, writeWholeFile, &context});
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    if (c.glb) {
      const std::vector<std::uint8_t> glb = canonicalGlb(c.json, c.bin);
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, glb.data(), unsigned(glb.size()), "");
    } else {
      if (c.json.size() > 0xffffffffu) fail("JSON larger than 4 GiB");
      ok = loader.LoadASCIIFromString(&model, &err, &warn, c.json.data(), unsigned(c.json.size()),
                                      "");
    }
  } catch (const std::exception &e) {
    fail("tinygltf: " + oneLine(e.what()));
  }
  // The schema checks should leave tinygltf nothing to complain about; if it does, its word
  // stands (it may have dropped a primitive it could not parse).
  if (!ok || !err.empty()) fail("tinygltf: " + oneLine(err));
  for (std::size_t start = 0; start < warn.size();) {
    const std::size_t end = std::min(warn.find('\n', start), warn.size());
    if (end > start) warnings.push_back("tinygltf: " + oneLine(warn.substr(start, end - start)));
    start = end + 1;
  }
  return model;
}

// ---- reading accessors -------------------------------------------------------------------------

// The bytes of a buffer view, checked against the buffer tinygltf loaded.
std::span<const unsigned char> viewBytes(const tinygltf::Model &model, int index,
                                         const std::string &where) {
  const tinygltf::BufferView &view = model.bufferViews.at(std::size_t(index));
  const std::vector<unsigned char> &data = model.buffers.at(std::size_t(view.buffer)).data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    fail(fmt::format("{}: bufferView {} ends past buffer {} ({})", where, index, view.buffer,
                     plural(data.size(), "byte")));
  return {data.data() + view.byteOffset, view.byteLength};
}

// `count` elements of `elementBytes` each, `stride` apart, from `offset` in buffer view `view`.
const unsigned char *elementBytes(const tinygltf::Model &model, int view, std::uint64_t offset,
                                  std::uint64_t count, std::uint64_t elementBytes,
                                  std::uint64_t stride, const std::string &where) {
  const std::span<const unsigned char> bytes = viewBytes(model, view, where);
  const std::uint64_t length = bytes.size();
  if (count == 0) return bytes.data();
  if (stride < elementBytes)
    fail(fmt::format("{}: bufferView {}: byteStride {} is less than one element ({} bytes)", where,
                     view, stride, elementBytes));
  if (offset > length || elementBytes > length - offset ||
      count - 1 > (length - offset - elementBytes) / stride)
    fail(fmt::format("{}: {} of {} bytes (stride {}) from byte {} do not fit in bufferView {} "
                     "({})",
                     where, plural(count, "element"), elementBytes, stride, offset, view,
                     plural(length, "byte")));
  return bytes.data() + offset;
}

template <class T> T load(const unsigned char *p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// One component as double: exact for every integer type and for float. Normalized integers map
// to [0, 1] or [-1, 1] as glTF 2.0, 3.11 defines.
double component(const unsigned char *p, int type, bool normalized) {
  switch (type) {
  case TINYGLTF_COMPONENT_TYPE_BYTE:
    return normalized ? std::max(load<std::int8_t>(p) / 127.0, -1.0) : load<std::int8_t>(p);
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
    return normalized ? load<std::uint8_t>(p) / 255.0 : load<std::uint8_t>(p);
  case TINYGLTF_COMPONENT_TYPE_SHORT:
    return normalized ? std::max(load<std::int16_t>(p) / 32767.0, -1.0) : load<std::int16_t>(p);
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
    return normalized ? load<std::uint16_t>(p) / 65535.0 : load<std::uint16_t>(p);
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    return normalized ? load<std::uint32_t>(p) / 4294967295.0 : load<std::uint32_t>(p);
  default:
    return load<float>(p);
  }
}

// An accessor's elements, `components` values each (its type must have that many), with sparse
// substitution applied. T is float for attributes and std::uint32_t for indices.
template <class T>
std::vector<T> readAccessor(const tinygltf::Model &model, int index, int components,
                            const std::string &where) {
  const tinygltf::Accessor &a = model.accessors.at(std::size_t(index));
  const std::string at = fmt::format("{}: accessor {}", where, index);
  if (tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != components)
    fail(fmt::format("{}: has {} components per element, {} expected", at,
                     tinygltf::GetNumComponentsInType(std::uint32_t(a.type)), components));
  const std::uint64_t size = componentBytes(std::uint64_t(a.componentType));
  const std::uint64_t elementSize = size * std::uint64_t(components);
  if (a.bufferView < 0 && a.count > kMaxImportedVertices)
    fail(fmt::format("{}: {} without a bufferView exceed the import limit ({})", at,
                     plural(a.count, "element"), kMaxImportedVertices));
  const unsigned char *base = nullptr;
  std::uint64_t stride = elementSize;
  if (a.bufferView >= 0) {
    const std::uint64_t viewStride = model.bufferViews.at(std::size_t(a.bufferView)).byteStride;
    stride = viewStride ? viewStride : elementSize;
    base = elementBytes(model, a.bufferView, a.byteOffset, a.count, elementSize, stride, at);
  }
  std::vector<T> out(a.count * std::size_t(components), T(0)); // no bufferView: zeros
  if (base)
    for (std::size_t e = 0; e < a.count; ++e)
      for (int c = 0; c < components; ++c)
        out[e * components + c] =
            T(component(base + e * stride + c * size, a.componentType, a.normalized));
  if (!a.sparse.isSparse) return out;
  const auto &s = a.sparse;
  const std::uint64_t indexSize = componentBytes(std::uint64_t(s.indices.componentType));
  const unsigned char *indices =
      elementBytes(model, s.indices.bufferView, std::uint64_t(s.indices.byteOffset),
                   std::uint64_t(s.count), indexSize, indexSize, at + " sparse.indices");
  const unsigned char *values =
      elementBytes(model, s.values.bufferView, std::uint64_t(s.values.byteOffset),
                   std::uint64_t(s.count), elementSize, elementSize, at + " sparse.values");
  for (std::size_t k = 0; k < std::size_t(s.count); ++k) {
    const auto target =
        std::uint64_t(component(indices + k * indexSize, s.indices.componentType, false));
    if (target >= a.count)
      fail(fmt::format("{}: sparse index {} out of range ({})", at, target,
                       plural(a.count, "element")));
    for (int c = 0; c < components; ++c)
      out[target * components + c] =
          T(component(values + k * elementSize + c * size, a.componentType, a.normalized));
  }
  return out;
}

// ---- primitives --------------------------------------------------------------------------------

std::string_view modeName(int mode) {
  switch (mode) {
  case TINYGLTF_MODE_POINTS:
    return "points";
  case TINYGLTF_MODE_LINE:
    return "lines";
  case TINYGLTF_MODE_LINE_LOOP:
    return "line loops";
  case TINYGLTF_MODE_LINE_STRIP:
    return "line strips";
  case TINYGLTF_MODE_TRIANGLE_STRIP:
    return "triangle strips";
  case TINYGLTF_MODE_TRIANGLE_FAN:
    return "triangle fans";
  default:
    return "triangles";
  }
}

bool isTriangleMode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

std::uint64_t triangleCount(int mode, std::uint64_t n) {
  if (mode == TINYGLTF_MODE_TRIANGLES) return n / 3;
  return n >= 3 ? n - 2 : 0;
}

// A triangle list from glTF's vertex order (glTF 2.0, 3.7.2.1): strips alternate their winding,
// so triangle i is (i, i+1, i+2) for even i and (i, i+2, i+1) for odd i; fans are
// (i+1, i+2, 0).
std::vector<std::uint32_t> triangleList(const std::vector<std::uint32_t> &v, int mode) {
  std::vector<std::uint32_t> t;
  t.reserve(triangleCount(mode, v.size()) * 3);
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    t.assign(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 3 * 3));
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < v.size(); ++i)
      t.insert(t.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
  } else {
    for (std::size_t i = 0; i + 2 < v.size(); ++i) t.insert(t.end(), {v[i + 1], v[i + 2], v[0]});
  }
  return t;
}

// The unit normal of a triangle by its winding; +z for a degenerate one (glTF 2.0, 3.7.2.1 asks
// for flat normals when a primitive has none).
glm::vec3 faceNormal(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::dvec3 n = glm::cross(glm::dvec3(b) - glm::dvec3(a), glm::dvec3(c) - glm::dvec3(a));
  const double length = glm::length(n);
  if (!(length > 0.0) || !std::isfinite(length)) return {0.0f, 0.0f, 1.0f};
  return glm::vec3(n / length);
}

// A unit vector, or nullopt for a zero or non-finite one.
std::optional<glm::vec3> unit(glm::dvec3 v) {
  const double length = glm::length(v);
  if (!(length > 1e-30) || !std::isfinite(length)) return std::nullopt;
  return glm::vec3(v / length);
}

struct PrimitiveData {
  std::vector<float> positions;              // 3 per vertex
  std::optional<std::vector<float>> normals; // 3 per vertex
  std::vector<float> uvs;                    // 2 per vertex, or empty (all 0)
  std::vector<std::uint32_t> triangles;      // 3 per triangle
};

// The mesh in shadelab's convention. Given normals are normalised; a zero or non-finite one is
// replaced, at each triangle that uses it, by that triangle's face normal. Without normals every
// triangle gets three vertices of its own with its face normal.
Mesh buildMesh(const PrimitiveData &d) {
  const std::size_t n = d.positions.size() / 3;
  auto position = [&](std::size_t i) { return glm::make_vec3(&d.positions[3 * i]); };
  auto uv = [&](std::size_t i) {
    return d.uvs.empty() ? glm::vec2(0.0f) : glm::make_vec2(&d.uvs[2 * i]);
  };
  Mesh mesh;
  std::vector<bool> bad;
  if (d.normals) {
    mesh.vertices.resize(n);
    bad.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      const std::optional<glm::vec3> normal =
          unit(glm::dvec3(glm::make_vec3(&(*d.normals)[3 * i])));
      bad[i] = !normal;
      mesh.vertices[i] = {position(i), normal.value_or(glm::vec3(0, 0, 1)), uv(i)};
    }
    mesh.indices = d.triangles;
    if (std::none_of(bad.begin(), bad.end(), [](bool b) { return b; })) return mesh;
  } else {
    mesh.vertices.reserve(d.triangles.size());
    mesh.indices.reserve(d.triangles.size());
  }
  for (std::size_t t = 0; t + 2 < d.triangles.size(); t += 3) {
    const std::uint32_t *corner = &d.triangles[t];
    const glm::vec3 normal =
        faceNormal(position(corner[0]), position(corner[1]), position(corner[2]));
    for (int k = 0; k < 3; ++k) {
      if (d.normals && !bad[corner[k]]) continue;
      const auto next = std::uint32_t(mesh.vertices.size());
      mesh.vertices.push_back({position(corner[k]), normal, uv(corner[k])});
      if (d.normals)
        mesh.indices[t + k] = next;
      else
        mesh.indices.push_back(next);
    }
  }
  return mesh;
}

// ---- the conversion ----------------------------------------------------------------------------

struct Converter {
  const tinygltf::Model &model;
  const Source &source;
  const std::vector<std::string> &imageNames;
  GltfModel out;
  std::map<std::tuple<int, int, int>, std::uint32_t> meshes; // (mesh, primitive, uv set)
  std::map<int, std::uint32_t> images;                       // glTF image -> scene image
  std::map<std::string, std::uint32_t> imageSources;         // buffer view or file -> scene image
  std::vector<int> uvSets;                                   // per glTF material
  std::optional<std::uint32_t> defaultMaterial;
  std::set<std::pair<int, int>> warnedPrimitives;
  std::uint64_t vertexTotal = 0, triangleTotal = 0; // in meshes
  std::uint64_t instancedVertices = 0;              // in objects: a mesh counts per instance

  void warn(std::string message) { out.warnings.push_back(std::move(message)); }
};

std::string meshLabel(const tinygltf::Model &model, int mesh) {
  const std::string &name = model.meshes[std::size_t(mesh)].name;
  return name.empty() ? fmt::format("mesh {}", mesh)
                      : fmt::format("mesh {} ({})", nameForMessage(name), mesh);
}

// Reads one primitive's attributes and triangles, checking every index.
PrimitiveData readPrimitive(Converter &cv, int meshIndex, int primitiveIndex, int uvSet) {
  const tinygltf::Primitive &p =
      cv.model.meshes[std::size_t(meshIndex)].primitives[std::size_t(primitiveIndex)];
  const std::string where = fmt::format("meshes[{}].primitives[{}]", meshIndex, primitiveIndex);
  PrimitiveData d;
  d.positions =
      readAccessor<float>(cv.model, p.attributes.at("POSITION"), 3, where + ".attributes.POSITION");
  const std::size_t n = d.positions.size() / 3;
  if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end())
    d.normals = readAccessor<float>(cv.model, it->second, 3, where + ".attributes.NORMAL");
  const std::string uvName = fmt::format("TEXCOORD_{}", uvSet);
  if (auto it = p.attributes.find(uvName); it != p.attributes.end())
    d.uvs = readAccessor<float>(cv.model, it->second, 2, where + ".attributes." + uvName);
  else if (uvSet > 0)
    cv.warn(fmt::format("{}: no {} for its material's texture; uv = 0", where, uvName));
  for (std::size_t i = 0; i < d.positions.size(); ++i)
    if (!std::isfinite(d.positions[i]))
      fail(fmt::format("{}.attributes.POSITION: vertex {} is not finite", where, i / 3));
  for (std::size_t i = 0; i < d.uvs.size(); ++i)
    if (!std::isfinite(d.uvs[i]))
      fail(fmt::format("{}.attributes.{}: vertex {} is not finite", where, uvName, i / 2));
  std::vector<std::uint32_t> order;
  if (p.indices >= 0) {
    order = readAccessor<std::uint32_t>(cv.model, p.indices, 1, where + ".indices");
    for (std::size_t i = 0; i < order.size(); ++i)
      if (order[i] >= n)
        fail(fmt::format("{}.indices: accessor {}: index {} (element {}) out of range ({})", where,
                         p.indices, order[i], i, plural(n, "vertex", "vertices")));
  } else {
    if (n > 0xffffffffu) fail(fmt::format("{}: more than 2^32 vertices", where));
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  }
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode == TINYGLTF_MODE_TRIANGLES && order.size() % 3 != 0)
    cv.warn(fmt::format("{}: {} is not a multiple of 3; the last {} ignored", where,
                        p.indices >= 0 ? plural(order.size(), "index", "indices")
                                       : plural(order.size(), "vertex", "vertices"),
                        order.size() % 3 == 1 ? "is" : "2 are"));
  const std::uint64_t triangles = triangleCount(mode, order.size());
  if (triangles > kMaxTrianglesPerObject)
    fail(fmt::format("{}: {} exceed the limit of {} per object", where,
                     plural(triangles, "triangle"), kMaxTrianglesPerObject));
  cv.triangleTotal += triangles;
  cv.vertexTotal += d.normals ? n + 3 * triangles : 3 * triangles; // at most, before building
  if (cv.triangleTotal > kMaxImportedVertices || cv.vertexTotal > kMaxImportedVertices)
    fail(fmt::format("{}: the model exceeds the import limit of {} vertices or triangles", where,
                     kMaxImportedVertices));
  d.triangles = triangleList(order, mode);
  return d;
}

// The scene mesh of one primitive with the given uv set: built once, shared by every instance.
std::uint32_t primitiveMesh(Converter &cv, int mesh, int primitive, int uvSet) {
  const auto key = std::make_tuple(mesh, primitive, uvSet);
  if (auto it = cv.meshes.find(key); it != cv.meshes.end()) return it->second;
  cv.out.scene.meshes.push_back(buildMesh(readPrimitive(cv, mesh, primitive, uvSet)));
  const auto index = std::uint32_t(cv.out.scene.meshes.size() - 1);
  cv.meshes.emplace(key, index);
  return index;
}

// ---- materials and textures --------------------------------------------------------------------

double numberIn(const tinygltf::Value &object, const std::string &key, double fallback) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  const tinygltf::Value &v = object.Get(key);
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

std::optional<glm::dvec3> vec3In(const tinygltf::Value &object, const std::string &key) {
  if (!object.IsObject() || !object.Has(key)) return std::nullopt;
  const tinygltf::Value &v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 3) return std::nullopt;
  return glm::dvec3(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble(),
                    v.Get(2).GetNumberAsDouble());
}

std::optional<glm::vec2> vec2In(const tinygltf::Value &object, const std::string &key) {
  if (!object.IsObject() || !object.Has(key)) return std::nullopt;
  const tinygltf::Value &v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 2) return std::nullopt;
  return glm::vec2(float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble()));
}

const tinygltf::Value *extension(const tinygltf::ExtensionMap &extensions,
                                 const std::string &name) {
  const auto it = extensions.find(name);
  return it == extensions.end() ? nullptr : &it->second;
}

// α from roughness (Walter et al.'s Blinn-Phong equivalent of a Beckmann lobe, with glTF's
// α_r = roughness²): α = 2/r⁴ − 2, r clamped to [0.05, 1], α clamped to [1, 10000].
float shininessFromRoughness(double roughness) {
  const double r = std::clamp(roughness, 0.05, 1.0);
  return float(std::clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 10000.0));
}

WrapMode wrapMode(int gl) {
  if (gl == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return WrapMode::Mirror;
  if (gl == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return WrapMode::Clamp;
  return WrapMode::Repeat;
}

// Mipmapped or undefined minification: trilinear (mipmaps are generated).
TextureFilter textureFilter(int minFilter) {
  if (minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) return TextureFilter::Nearest;
  if (minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR) return TextureFilter::Linear;
  return TextureFilter::Trilinear;
}

// The scene image of glTF image `index`, decoded on first use.
std::uint32_t sceneImage(Converter &cv, int index) {
  if (auto it = cv.images.find(index); it != cv.images.end()) return it->second;
  const tinygltf::Image &image = cv.model.images.at(std::size_t(index));
  const std::string &name = cv.imageNames.at(std::size_t(index));
  // Images that share a buffer view or file share one decoded image: a small file must not
  // decode the same large image many times.
  const std::string source = image.bufferView >= 0 ? fmt::format("bufferView {}", image.bufferView)
                             : image.uri.empty()   ? std::string()
                                                   : "uri " + image.uri;
  if (auto it = cv.imageSources.find(source); !source.empty() && it != cv.imageSources.end())
    return cv.images[index] = it->second;
  if (image.image.empty()) fail(fmt::format("images[{}]: no image data", index));
  Result<TextureImage> decoded =
      decodeTextureImage(image.image.data(), image.image.size(), name, image.mimeType, true);
  if (!decoded) fail(fmt::format("images[{}]: {}", index, oneLine(decoded.error().message)));
  // An external file (not a buffer view or data URI): a scene file can refer to it too.
  if (image.bufferView < 0 && !image.uri.empty() && image.uri.rfind("data:", 0) != 0)
    decoded->source = imageFileSource(name, true);
  cv.out.scene.images.push_back(std::move(decoded.value()));
  const auto sceneIndex = std::uint32_t(cv.out.scene.images.size() - 1);
  cv.images.emplace(index, sceneIndex);
  if (!source.empty()) cv.imageSources.emplace(source, sceneIndex);
  return sceneIndex;
}

// The base colour texture of material `index`, and the uv set it reads.
std::optional<TextureRef> baseColorTexture(Converter &cv, int index, int &uvSet) {
  const tinygltf::TextureInfo &info =
      cv.model.materials[std::size_t(index)].pbrMetallicRoughness.baseColorTexture;
  uvSet = 0;
  if (info.index < 0) return std::nullopt;
  const tinygltf::Texture &texture = cv.model.textures.at(std::size_t(info.index));
  if (texture.source < 0) {
    cv.warn(fmt::format("materials[{}]: texture {} has no source image (an extension's format?); "
                        "the material is untextured",
                        index, info.index));
    return std::nullopt;
  }
  TextureRef ref;
  ref.image = sceneImage(cv, texture.source);
  if (texture.sampler >= 0) {
    const tinygltf::Sampler &s = cv.model.samplers.at(std::size_t(texture.sampler));
    ref.wrap = {wrapMode(s.wrapS), wrapMode(s.wrapT)};
    ref.filter = textureFilter(s.minFilter);
  }
  uvSet = info.texCoord;
  if (const tinygltf::Value *t = extension(info.extensions, "KHR_texture_transform")) {
    ref.offset = vec2In(*t, "offset").value_or(glm::vec2(0.0f));
    ref.scale = vec2In(*t, "scale").value_or(glm::vec2(1.0f));
    ref.rotation = float(numberIn(*t, "rotation", 0.0));
    uvSet = int(numberIn(*t, "texCoord", uvSet));
  }
  return ref;
}

// glTF metallic-roughness onto Phong (docs/gltf.md, "Materials").
Material convertMaterial(const tinygltf::Material &m, std::string name) {
  Material out;
  out.name = std::move(name);
  const tinygltf::PbrMetallicRoughness &pbr = m.pbrMetallicRoughness;
  glm::dvec3 base(1.0);
  if (pbr.baseColorFactor.size() >= 3)
    base = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
  const double metallic = std::clamp(pbr.metallicFactor, 0.0, 1.0);
  out.diffuse = glm::vec3(base);
  out.ambient = out.diffuse;
  if (const tinygltf::Value *s = extension(m.extensions, "KHR_materials_specular"))
    out.specular = glm::vec3(vec3In(*s, "specularColorFactor").value_or(glm::dvec3(1.0)) *
                             numberIn(*s, "specularFactor", 1.0));
  else
    out.specular = glm::vec3(0.04 * (1.0 - metallic) + base * metallic);
  out.shininess = shininessFromRoughness(pbr.roughnessFactor);
  out.specularModel = SpecularModel::Blinn;
  glm::dvec3 emissive(0.0);
  if (m.emissiveFactor.size() == 3)
    emissive = {m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]};
  if (const tinygltf::Value *e = extension(m.extensions, "KHR_materials_emissive_strength"))
    emissive *= numberIn(*e, "emissiveStrength", 1.0);
  out.emissive = glm::vec3(emissive);
  if (!std::isfinite(out.emissive.x + out.emissive.y + out.emissive.z))
    fail(fmt::format("material {}: emissive colour overflows a 32-bit float",
                     nameForMessage(out.name)));
  return out;
}

void importMaterials(Converter &cv) {
  for (std::size_t i = 0; i < cv.model.materials.size(); ++i) {
    const tinygltf::Material &m = cv.model.materials[i];
    Material material = convertMaterial(m, m.name.empty() ? fmt::format("material {}", i) : m.name);
    int uvSet = 0;
    material.texture = baseColorTexture(cv, int(i), uvSet);
    cv.uvSets.push_back(uvSet);
    if (m.alphaMode != "OPAQUE")
      cv.warn(fmt::format("materials[{}]: alphaMode {} is drawn opaque", i, m.alphaMode));
    cv.out.scene.materials.push_back(std::move(material));
  }
}

std::uint32_t defaultMaterial(Converter &cv) {
  if (!cv.defaultMaterial) {
    cv.out.scene.materials.push_back(convertMaterial(tinygltf::Material(), "default"));
    cv.defaultMaterial = std::uint32_t(cv.out.scene.materials.size() - 1);
  }
  return *cv.defaultMaterial;
}

// ---- the node hierarchy ------------------------------------------------------------------------

glm::dmat4 localMatrix(const tinygltf::Node &n, int index) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m = glm::make_mat4(n.matrix.data());   // column-major, as glTF
    m[0][3] = m[1][3] = m[2][3] = 0.0, m[3][3] = 1.0; // affine within 1e-6: made exact
    return m;
  }
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::make_vec3(n.translation.data()));
  if (n.rotation.size() == 4) {
    glm::dquat q;
    q.x = n.rotation[0], q.y = n.rotation[1], q.z = n.rotation[2], q.w = n.rotation[3];
    const double length = glm::length(q);
    if (!(length > 1e-12)) fail(fmt::format("nodes[{}].rotation: the quaternion is zero", index));
    m *= glm::mat4_cast(q / length);
  }
  if (n.scale.size() == 3) m = glm::scale(m, glm::make_vec3(n.scale.data()));
  return m;
}

// Every node's parent (−1 for none), after checking that the nodes form disjoint trees: no node
// with two parents, no cycle.
std::vector<int> parents(const tinygltf::Model &model) {
  std::vector<int> parent(model.nodes.size(), -1);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    for (int child : model.nodes[n].children) {
      if (std::size_t(child) == n)
        fail(fmt::format("nodes[{}]: the node is its own child (a cycle)", n));
      if (parent[std::size_t(child)] >= 0)
        fail(fmt::format("nodes[{}]: the node has two parents (nodes {} and {})", child,
                         parent[std::size_t(child)], n));
      parent[std::size_t(child)] = int(n);
    }
  // Each node has at most one parent, so a cycle shows as a walk up that meets itself.
  std::vector<std::uint8_t> state(model.nodes.size(), 0); // 0 unseen, 1 on this walk, 2 done
  for (std::size_t start = 0; start < model.nodes.size(); ++start) {
    int n = int(start);
    while (n >= 0 && state[std::size_t(n)] == 0)
      state[std::size_t(n)] = 1, n = parent[std::size_t(n)];
    if (n >= 0 && state[std::size_t(n)] == 1) {
      std::string cycle = std::to_string(n);
      for (int m = parent[std::size_t(n)]; m != n; m = parent[std::size_t(m)])
        cycle = std::to_string(m) + " → " + cycle;
      fail(fmt::format("nodes: the hierarchy has a cycle ({} → {})", n, cycle));
    }
    for (n = int(start); n >= 0 && state[std::size_t(n)] == 1; n = parent[std::size_t(n)])
      state[std::size_t(n)] = 2;
  }
  return parent;
}

// World matrices of the nodes in the scene (nullopt for the others), root first, without
// recursion (a deep hierarchy must not exhaust the stack).
std::vector<std::optional<glm::dmat4>> worldMatrices(const tinygltf::Model &model, int scene) {
  const std::vector<int> parent = parents(model);
  std::vector<std::optional<glm::dmat4>> world(model.nodes.size());
  std::vector<int> stack;
  for (int root : model.scenes[std::size_t(scene)].nodes) {
    if (parent[std::size_t(root)] >= 0)
      fail(fmt::format("scenes[{}].nodes: node {} is a child of node {}; a scene lists root nodes",
                       scene, root, parent[std::size_t(root)]));
    stack.push_back(root);
  }
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const int p = parent[std::size_t(n)];
    const glm::dmat4 local = localMatrix(model.nodes[std::size_t(n)], n);
    world[std::size_t(n)] = p >= 0 ? *world[std::size_t(p)] * local : local;
    for (int child : model.nodes[std::size_t(n)].children) stack.push_back(child);
  }
  return world;
}

// The matrix as the renderer will use it (float), with an invertible upper 3×3 (the normal
// matrix is its inverse-transpose); nullopt otherwise.
std::optional<glm::mat4> usableMatrix(const glm::dmat4 &m) {
  const glm::mat4 f(m);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(f[c][r])) return std::nullopt;
  const glm::mat3 upper(f);
  if (!std::isnormal(glm::determinant(upper))) return std::nullopt;
  const glm::mat3 inverse = glm::inverse(upper);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(inverse[c][r])) return std::nullopt;
  return f;
}

std::string nodeLabel(const tinygltf::Model &model, int index) {
  const tinygltf::Node &n = model.nodes[std::size_t(index)];
  if (!n.name.empty()) return n.name;
  if (n.mesh >= 0 && !model.meshes[std::size_t(n.mesh)].name.empty())
    return model.meshes[std::size_t(n.mesh)].name;
  return fmt::format("node {}", index);
}

void importMeshNode(Converter &cv, int index, const glm::dmat4 &world) {
  const tinygltf::Node &node = cv.model.nodes[std::size_t(index)];
  const std::optional<glm::mat4> matrix = usableMatrix(world);
  if (!matrix) {
    cv.warn(fmt::format("nodes[{}]: its world matrix is singular or overflows (a zero scale?); "
                        "its mesh is skipped",
                        index));
    return;
  }
  const tinygltf::Mesh &mesh = cv.model.meshes[std::size_t(node.mesh)];
  const bool morphs = std::any_of(mesh.primitives.begin(), mesh.primitives.end(),
                                  [](const tinygltf::Primitive &p) { return !p.targets.empty(); });
  if (morphs && cv.warnedPrimitives.insert({node.mesh, -1}).second)
    cv.warn(fmt::format("{}: morph targets are ignored (the base shape is imported)",
                        meshLabel(cv.model, node.mesh)));
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive &primitive = mesh.primitives[p];
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    const bool hasPosition = primitive.attributes.count("POSITION") > 0;
    if (!isTriangleMode(mode) || !hasPosition) {
      if (cv.warnedPrimitives.insert({node.mesh, int(p)}).second)
        cv.warn(fmt::format("{} primitive {}: {} skipped", meshLabel(cv.model, node.mesh), p,
                            hasPosition ? std::string(modeName(mode)) + " are"
                                        : std::string("no POSITION; the primitive is")));
      continue;
    }
    Object object;
    object.name = fmt::format("{}/primitive {}", nodeLabel(cv.model, index), p);
    object.material =
        primitive.material >= 0 ? std::uint32_t(primitive.material) : defaultMaterial(cv);
    const int uvSet = primitive.material >= 0 ? cv.uvSets[std::size_t(primitive.material)] : 0;
    object.mesh.type = MeshType::Triangles;
    object.mesh.meshIndex = primitiveMesh(cv, node.mesh, int(p), uvSet);
    object.parent = *matrix;
    const Mesh &built = cv.out.scene.meshes[object.mesh.meshIndex];
    if (built.indices.empty()) {
      if (cv.warnedPrimitives.insert({node.mesh, int(p)}).second)
        cv.warn(fmt::format("{} primitive {}: no triangles; skipped",
                            meshLabel(cv.model, node.mesh), p));
      continue;
    }
    cv.instancedVertices += built.vertices.size();
    if (cv.out.scene.objects.size() >= kMaxImportedObjects ||
        cv.instancedVertices > kMaxInstancedVertices)
      fail(fmt::format("nodes[{}]: the model exceeds the import limit of {} objects or {} "
                       "vertices counted per instance",
                       index, kMaxImportedObjects, kMaxInstancedVertices));
    cv.out.scene.objects.push_back(std::move(object));
  }
}

// ---- cameras and lights ------------------------------------------------------------------------

// A node's frame for cameras and lights: position, and its −Z (forward) and +Y (up) axes,
// normalised; nullopt when the matrix collapses them.
struct Frame {
  glm::vec3 position, forward, up;
};

std::optional<Frame> nodeFrame(const glm::dmat4 &world) {
  const std::optional<glm::vec3> forward = unit(-glm::dvec3(world[2]));
  const std::optional<glm::vec3> up = unit(glm::dvec3(world[1]));
  const glm::vec3 position(world[3]);
  if (!forward || !up || !std::isfinite(position.x + position.y + position.z)) return std::nullopt;
  if (glm::length(glm::cross(*forward, *up)) < 1e-6f) return std::nullopt;
  return Frame{position, *forward, *up};
}

// glTF gives a spot light's falloff from the inner to the outer cone (KHR_lights_punctual:
// (cos θ − cos outer)/(cos inner − cos outer), clamped, squared); shadelab has cos^e. e is chosen
// so the two agree halfway between the cones; 0 (a hard edge) when they coincide.
float spotExponent(double inner, double outer) {
  const double mid = 0.5 * (inner + outer);
  const double cosMid = std::cos(mid);
  if (outer - inner < 1e-6 || !(cosMid > 0.0) || !(cosMid < 1.0)) return 0.0f;
  const double t = (cosMid - std::cos(outer)) / (std::cos(inner) - std::cos(outer));
  return float(std::clamp(std::log(t * t) / std::log(cosMid), 0.0, 1000.0));
}

void importLight(Converter &cv, int nodeIndex, const glm::dmat4 &world) {
  const tinygltf::Value *ext =
      extension(cv.model.nodes[std::size_t(nodeIndex)].extensions, "KHR_lights_punctual");
  if (!ext || !ext->IsObject() || !ext->Has("light")) return;
  const int index = ext->Get("light").GetNumberAsInt();
  const tinygltf::Light &l = cv.model.lights.at(std::size_t(index));
  const std::optional<Frame> frame = nodeFrame(world);
  if (!frame) {
    cv.warn(fmt::format("nodes[{}]: light {} skipped: the node's matrix is degenerate", nodeIndex,
                        index));
    return;
  }
  Light light;
  light.name = l.name.empty() ? fmt::format("light {}", index) : l.name;
  glm::dvec3 colour(1.0);
  if (l.color.size() == 3) colour = {l.color[0], l.color[1], l.color[2]};
  light.diffuse = light.specular = glm::vec3(colour * l.intensity);
  if (!std::isfinite(light.diffuse.x + light.diffuse.y + light.diffuse.z))
    fail(fmt::format("KHR_lights_punctual lights[{}]: colour × intensity overflows a 32-bit float",
                     index));
  light.position = frame->position;
  light.direction = frame->forward;
  light.attenuation = {0.0f, 0.0f, 1.0f}; // inverse square, as glTF
  if (l.type == "directional") {
    light.type = LightType::Directional;
    light.attenuation = {1.0f, 0.0f, 0.0f};
  } else if (l.type == "spot") {
    light.type = LightType::Spot;
    light.cutoffDegrees = float(glm::degrees(l.spot.outerConeAngle));
    light.exponent = spotExponent(l.spot.innerConeAngle, l.spot.outerConeAngle);
  } else {
    light.type = LightType::Point;
  }
  cv.out.scene.lights.push_back(std::move(light));
}

// glTF cameras look down their node's −Z with +Y up. An infinite perspective (no zfar) gets a far
// plane beyond the model: 1.1 × the distance to the farthest corner of the world bounds, at
// least 2 × znear.
void importCamera(Converter &cv, int nodeIndex, const glm::dmat4 &world) {
  const int index = cv.model.nodes[std::size_t(nodeIndex)].camera;
  const tinygltf::Camera &c = cv.model.cameras.at(std::size_t(index));
  const std::optional<Frame> frame = nodeFrame(world);
  if (!frame) {
    cv.warn(fmt::format("nodes[{}]: camera {} skipped: the node's matrix is degenerate", nodeIndex,
                        index));
    return;
  }
  Camera camera;
  camera.position = frame->position;
  camera.target = frame->position + frame->forward;
  camera.up = frame->up;
  if (c.type == "orthographic") {
    camera.orthographic = true;
    camera.orthoHeight = float(2.0 * std::fabs(c.orthographic.ymag));
    camera.farPlane = float(c.orthographic.zfar);
    // glTF allows znear = 0 for orthographic cameras; shadelab needs near > 0.
    camera.nearPlane = std::max(float(c.orthographic.znear), camera.farPlane * 1e-6f);
  } else {
    camera.fovYDegrees = float(glm::degrees(c.perspective.yfov));
    camera.nearPlane = float(c.perspective.znear);
    if (c.perspective.zfar > 0.0) {
      camera.farPlane = float(c.perspective.zfar);
    } else {
      float farthest = 0.0f;
      for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? cv.out.boundsMax.x : cv.out.boundsMin.x,
                          (corner & 2) ? cv.out.boundsMax.y : cv.out.boundsMin.y,
                          (corner & 4) ? cv.out.boundsMax.z : cv.out.boundsMin.z);
        farthest = std::max(farthest, glm::length(p - camera.position));
      }
      camera.farPlane = std::max(1.1f * farthest, 2.0f * camera.nearPlane);
    }
  }
  if (!(camera.orthoHeight > 0.0f) || !(camera.farPlane > camera.nearPlane) ||
      !std::isfinite(camera.farPlane)) {
    cv.warn(
        fmt::format("cameras[{}]: skipped: its planes or size do not fit a 32-bit float", index));
    return;
  }
  cv.out.cameras.push_back(camera);
}

void computeBounds(Converter &cv) {
  glm::vec3 lo(FLT_MAX), hi(-FLT_MAX);
  for (const Object &o : cv.out.scene.objects)
    for (const Vertex &v : cv.out.scene.meshes[o.mesh.meshIndex].vertices) {
      const glm::vec3 p(o.parent * glm::vec4(v.position, 1.0f));
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
  if (cv.out.scene.objects.empty()) return;
  if (!std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z))
    fail("vertex positions overflow a 32-bit float in world space");
  cv.out.boundsMin = lo, cv.out.boundsMax = hi;
}

void warnIgnored(Converter &cv) {
  if (!cv.model.animations.empty())
    cv.warn(fmt::format("{} ignored (the rest pose is imported)",
                        plural(cv.model.animations.size(), "animation")));
  if (!cv.model.skins.empty())
    cv.warn(fmt::format("{} ignored (meshes are drawn unskinned)",
                        plural(cv.model.skins.size(), "skin")));
}

GltfModel convert(const tinygltf::Model &model, const Source &source,
                  const std::vector<std::string> &imageNames, std::vector<std::string> warnings) {
  if (model.scenes.empty()) fail("the file has no scenes (nothing to import)");
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (model.scenes[std::size_t(scene)].nodes.empty())
    fail(fmt::format("scenes[{}] has no nodes (nothing to import)", scene));
  Converter cv{model, source, imageNames};
  cv.out.warnings = std::move(warnings);
  cv.out.scene.source = source.name;
  importMaterials(cv);
  const std::vector<std::optional<glm::dmat4>> world = worldMatrices(model, scene);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    if (world[n] && model.nodes[n].mesh >= 0) importMeshNode(cv, int(n), *world[n]);
  computeBounds(cv);
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    if (!world[n]) continue;
    if (model.nodes[n].camera >= 0) importCamera(cv, int(n), *world[n]);
    importLight(cv, int(n), *world[n]);
  }
  warnIgnored(cv);
  return std::move(cv.out);
}

GltfModel importBytes(const std::uint8_t *data, std::size_t size, const Source &source) {
  if (!data || size == 0) fail("the file is empty");
  const Container container =
      isGlb(data, size) ? splitGlb(data, size)
                        : Container{std::string_view(reinterpret_cast<const char *>(data), size)};
  const Json json = parseJson(container.json);
  const Plan plan = checkSchema(json, container);
  std::vector<std::string> imageNames;
  const FileMap files = readExternalFiles(json, source, plan, imageNames);
  std::vector<std::string> warnings;
  const tinygltf::Model model = loadTinygltf(container, files, plan, warnings);
  return convert(model, source, imageNames, std::move(warnings));
}

Result<GltfModel> importCatching(const std::uint8_t *data, std::size_t size, const Source &source) {
  try {
    return importBytes(data, size, source);
  } catch (const ImportError &e) {
    return Error{source.name + ": " + e.message};
  } catch (const std::bad_alloc &) {
    return Error{source.name + ": out of memory"};
  } catch (const std::exception &e) {
    return Error{source.name + ": " + oneLine(e.what())};
  }
}

} // namespace

Result<GltfModel> importGltf(const std::filesystem::path &path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    return Error{fmt::format("{}: cannot open: {}", name,
                             fs::exists(path, ec) ? "not a file" : "no such file")};
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return Error{fmt::format("{}: cannot open: {}", name, ec.message())};
  std::vector<std::uint8_t> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char *>(bytes.data()), std::streamsize(size)))
    return Error{fmt::format("{}: cannot read: {}", name, std::strerror(errno))};
  return importCatching(bytes.data(), bytes.size(), Source{name, path.parent_path(), true});
}

Result<GltfModel> importGltfMemory(const std::uint8_t *data, std::size_t size,
                                   const std::string &name) {
  return importCatching(data, size, Source{name, {}, false});
}

} // namespace sl
