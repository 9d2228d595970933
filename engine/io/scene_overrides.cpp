#include "io/scene_overrides.h"

#include <fmt/format.h>

#include "core/text.h"
#include "io/json_reader.h"

namespace sl {

namespace {

using Json = nlohmann::ordered_json;

std::string escaped(std::string_view text) { return oneLine(text, {.escape = true}); }

bool isNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         kJsonPaths.punctuation.find(c) != std::string_view::npos;
}

// Where a path's text breaks the grammar: its 0-based position and the problem.
struct SyntaxError {
  std::size_t at;
  std::string problem;
};

// Reads the path of "PATH=VALUE" from the start of `text`, step by step; `pos` ends at the '='.
class PathReader {
public:
  explicit PathReader(std::string_view text) : text_(text) {}

  std::optional<SyntaxError> read(std::vector<OverrideStep> &steps, std::size_t &pos) {
    bool expectName = !startsWith('[');
    for (;;) {
      if (expectName) {
        const std::size_t start = pos_;
        while (pos_ < text_.size() && isNameChar(text_[pos_])) ++pos_;
        if (pos_ == start)
          return SyntaxError{start, fmt::format("expected a field name (letters, digits, _ and "
                                                "-; any other key as [\"key\"]), got {}",
                                                found())};
        steps.push_back({std::string(text_.substr(start, pos_ - start)), {}});
      }
      if (pos_ == text_.size()) return SyntaxError{pos_, "expected '=' and a JSON value"};
      const char c = text_[pos_];
      if (c == '=') break;
      if (c == '.') {
        ++pos_, expectName = true;
      } else if (c == '[') {
        if (std::optional<SyntaxError> e = bracket(steps)) return e;
        expectName = false;
      } else {
        return SyntaxError{pos_, fmt::format("expected '.', '[' or '=', got {}", found())};
      }
    }
    pos = pos_;
    return std::nullopt;
  }

private:
  bool startsWith(char c) const { return !text_.empty() && text_[0] == c; }
  std::string found() const {
    return pos_ < text_.size() ? fmt::format("'{}'", text_[pos_]) : "the end";
  }

  // "[n]" or "[\"key\"]", from the '['.
  std::optional<SyntaxError> bracket(std::vector<OverrideStep> &steps) {
    ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '"') {
      const std::size_t open = pos_;
      for (++pos_; pos_ < text_.size() && text_[pos_] != '"'; ++pos_)
        if (text_[pos_] == '\\') ++pos_; // skips the escaped character
      if (pos_ >= text_.size()) return SyntaxError{open, "the quoted key has no closing '\"'"};
      const std::string_view quoted = text_.substr(open, ++pos_ - open);
      try {
        steps.push_back({Json::parse(quoted).get<std::string>(), {}});
      } catch (const Json::exception &e) {
        return SyntaxError{open, fmt::format("the quoted key is not a JSON string ({})",
                                             withoutExceptionId(e.what()))};
      }
      return closingBracket("after the quoted key");
    }
    const std::size_t start = pos_;
    std::size_t index = 0;
    for (; pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9'; ++pos_) {
      if (index > (SIZE_MAX - 9) / 10) return SyntaxError{start, "the index is too large"};
      index = index * 10 + std::size_t(text_[pos_] - '0');
    }
    if (pos_ == start)
      return SyntaxError{pos_, fmt::format("expected an index (0, 1, ...) or a quoted key "
                                           "[\"key\"] after '[', got {}",
                                           found())};
    steps.push_back({{}, index});
    return closingBracket("after the index");
  }

  std::optional<SyntaxError> closingBracket(std::string_view after) {
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return std::nullopt;
    }
    return SyntaxError{pos_, fmt::format("expected ']' {}, got {}", after, found())};
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string canonicalPath(std::span<const OverrideStep> steps) {
  std::string path;
  for (const OverrideStep &s : steps)
    path = s.index ? indexPath(path, *s.index) : keyPath(kJsonPaths, path, s.key);
  return path;
}

// VALUE as JSON, through the reader scene files use (comments, duplicate keys, overflow).
Result<Json> parseValue(std::string_view text, std::string_view value) {
  Json parsed;
  Result<void> read = readJsonText(value, "value", [&](const JsonNode &root) { parsed = *root; });
  if (read) return parsed;
  // A bare word is the likeliest mistake: the shell took the quotes.
  const bool word = !value.empty() &&
                    ((value[0] >= 'a' && value[0] <= 'z') || (value[0] >= 'A' && value[0] <= 'Z'));
  const std::size_t eq = text.size() - value.size() - 1;
  return Error{
      escaped(fmt::format("-D {}: {}{}", text, read.error().message,
                          word ? fmt::format(" (a string is written in quotes: -D '{}=\"{}\"')",
                                             text.substr(0, eq), value)
                               : ""))};
}

// What a top-level array holds, for "the scene has 3 lights".
std::string_view elementNoun(std::string_view arrayPath) {
  if (arrayPath == "lights") return "light";
  if (arrayPath == "objects") return "object";
  return "element";
}

// lights[7] of 3: "the scene has 3 lights (lights[0] … lights[2]); -D does not append".
std::string outOfRange(std::string_view arrayPath, std::size_t size) {
  const std::string_view noun = elementNoun(arrayPath);
  const std::string owner = noun == "element" ? std::string(arrayPath) : "the scene";
  if (size == 0) return fmt::format("{} has no {}s; -D does not append", owner, noun);
  const std::string range =
      size == 1 ? indexPath(arrayPath, 0)
                : fmt::format("{} … {}", indexPath(arrayPath, 0), indexPath(arrayPath, size - 1));
  return fmt::format("{} has {} {}{} ({}); -D does not append", owner, size, noun,
                     size == 1 ? "" : "s", range);
}

// A key that is not in `object` (at `objectPath`) and has more steps after it.
std::string missingKey(const Json &object, std::string_view objectPath, const std::string &key) {
  std::vector<std::string> keys;
  for (const auto &[k, v] : object.items()) keys.push_back(k);
  const std::vector<std::string_view> names(keys.begin(), keys.end());
  const std::string hint = spellingHint(key, names);
  if (objectPath == "materials") return fmt::format("no material '{}'{}", key, hint);
  return fmt::format("not in the file{}; only the last step of a -D path may be missing (set "
                     "{} as a whole)",
                     hint, keyPath(kJsonPaths, objectPath, key));
}

Error overrideError(const SceneOverride &o, const std::filesystem::path &source,
                    std::string_view path, std::string_view problem) {
  return Error{escaped(fmt::format("-D {}: ", o.pathText)) +
               fileError(source, path, problem).message};
}

// Moves `node` one step along o.steps[i]; `path` follows it.
Result<void> step(Json *&node, std::string &path, const SceneOverride &o, std::size_t i,
                  const std::filesystem::path &source) {
  const OverrideStep &s = o.steps[i];
  if (s.index) {
    if (!node->is_array())
      return overrideError(
          o, source, path,
          fmt::format("is {}, so it has no element [{}]", describeJson(*node), *s.index));
    if (*s.index >= node->size())
      return overrideError(o, source, indexPath(path, *s.index), outOfRange(path, node->size()));
    node = &(*node)[*s.index];
    path = indexPath(path, *s.index);
    return {};
  }
  if (!node->is_object())
    return overrideError(o, source, path,
                         fmt::format("is {}, so it has no field '{}'", describeJson(*node), s.key));
  const bool last = i + 1 == o.steps.size();
  const bool topLevel = path.empty();
  if (!node->contains(s.key) && !last) {
    // A section the file leaves out means its defaults, as an empty object does.
    if (!topLevel || o.steps[i + 1].index)
      return overrideError(o, source, keyPath(kJsonPaths, path, s.key),
                           topLevel ? outOfRange(s.key, 0) : missingKey(*node, path, s.key));
    (*node)[s.key] = Json::object();
  }
  node = &(*node)[s.key];
  path = keyPath(kJsonPaths, path, s.key);
  return {};
}

// Whether `path` is `prefix` or lies beneath it ("lights[0].diffuse" beneath "lights[0]").
bool beneath(std::string_view path, std::string_view prefix) {
  return path.substr(0, prefix.size()) == prefix &&
         (path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[');
}

} // namespace

Result<SceneOverride> parseOverride(std::string_view text) {
  SceneOverride o;
  o.text = text;
  std::size_t eq = 0;
  if (std::optional<SyntaxError> e = PathReader(text).read(o.steps, eq))
    return Error{escaped(fmt::format("-D {}: column {}: {}", text, e->at + 1, e->problem))};
  o.pathText = text.substr(0, eq);
  o.path = canonicalPath(o.steps);
  const std::string_view value = text.substr(eq + 1);
  if (value.find_first_not_of(" \t") == std::string_view::npos)
    return Error{
        escaped(fmt::format("-D {}: column {}: expected a JSON value after '='", text, eq + 2))};
  Result<Json> parsed = parseValue(text, value);
  if (!parsed) return parsed.error();
  o.value = std::move(*parsed);
  return o;
}

Result<std::vector<SceneOverride>> parseOverrides(std::span<const std::string> texts) {
  std::vector<SceneOverride> out;
  for (const std::string &t : texts) {
    Result<SceneOverride> o = parseOverride(t);
    if (!o) return o.error();
    out.push_back(std::move(*o));
  }
  return out;
}

Result<void> applyOverrides(nlohmann::ordered_json &scene, std::span<const SceneOverride> overrides,
                            const std::filesystem::path &source) {
  for (const SceneOverride &o : overrides) {
    Json *node = &scene;
    std::string path;
    for (std::size_t i = 0; i < o.steps.size(); ++i)
      if (Result<void> ok = step(node, path, o, i, source); !ok) return ok;
    *node = o.value;
  }
  return {};
}

const SceneOverride *overrideBehind(std::span<const SceneOverride> overrides,
                                    std::string_view pathAndProblem) {
  const std::string_view errorPath = pathAndProblem.substr(0, pathAndProblem.find(": "));
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    const std::string path = escaped(it->path);
    if (beneath(errorPath, path) || beneath(path, errorPath)) return &*it;
  }
  return nullptr;
}

std::string overrideSetting(std::span<const std::string> texts, std::string_view field) {
  Result<std::vector<SceneOverride>> overrides = parseOverrides(texts);
  if (!overrides) return {};
  const SceneOverride *o = overrideBehind(*overrides, field);
  return o ? escaped("-D " + o->pathText) : std::string();
}

Error blameOverrides(const Error &error, std::span<const SceneOverride> overrides,
                     const std::filesystem::path &source) {
  if (overrides.empty()) return error;
  const std::string prefix = escaped(source.string()) + ": ";
  const std::string_view message = error.message;
  if (message.substr(0, prefix.size()) == prefix)
    if (const SceneOverride *o = overrideBehind(overrides, message.substr(prefix.size())))
      return Error{escaped(fmt::format("-D {}: ", o->pathText)) + error.message};
  std::string all;
  for (const SceneOverride &o : overrides) all += (all.empty() ? "-D " : ", -D ") + o.pathText;
  return Error{escaped(fmt::format("with {}: ", all)) + error.message};
}

Error overridesNeedASceneFile(const std::filesystem::path &model) {
  return Error{escaped(fmt::format(
      "{}: -D applies to scene files, and this is a glTF model (place it in a scene with "
      "\"mesh\": {{\"type\": \"gltf\", \"path\": ...}} to override its scene)",
      model.string()))};
}

} // namespace sl
