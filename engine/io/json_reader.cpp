#include "io/json_reader.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>
#include <vector>

#include "core/text.h"

namespace sl {

namespace {

using OrderedJson = nlohmann::ordered_json;

std::string quoteAsJson(std::string_view key) { return OrderedJson(std::string(key)).dump(); }

bool isPlainKey(const PathStyle &style, std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           style.punctuation.find(c) != std::string_view::npos;
  });
}

std::string joinNames(FieldNames names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

// Follows the parser's events to know the path of the value being parsed: duplicate keys (which
// nlohmann would silently collapse) and number overflow (which it reports without a position) are
// then reported with their field path.
class ParsePath {
public:
  bool onEvent(OrderedJson::parse_event_t event, const OrderedJson &parsed) {
    using E = OrderedJson::parse_event_t;
    switch (event) {
    case E::object_start:
    case E::array_start:
      elementStarted();
      frames_.push_back({event == E::array_start, 0, {}, {}});
      break;
    case E::object_end:
    case E::array_end:
      frames_.pop_back();
      break;
    case E::key: {
      Frame &top = frames_.back();
      top.key = parsed.get<std::string>();
      if (!top.keys.insert(top.key).second) failAt(currentValuePath(), "duplicate field");
      break;
    }
    case E::value:
      elementStarted();
      break;
    }
    return true;
  }

  // The path of the value the parser is at: the current key of the innermost object, or the next
  // element of the innermost array.
  std::string currentValuePath() const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame &f = frames_[i];
      // An enclosing array's element has been counted when it started; the innermost array's
      // element being parsed has not.
      const std::size_t index = i + 1 < frames_.size() ? f.elements - 1 : f.elements;
      path = f.array ? indexPath(path, index) : keyPath(kJsonPaths, path, f.key);
    }
    return path;
  }

private:
  struct Frame {
    bool array;
    std::size_t elements; // arrays: elements started so far
    std::string key;      // objects: the key last read
    std::unordered_set<std::string> keys;
  };

  void elementStarted() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
  }
  std::vector<Frame> frames_;
};

} // namespace

const PathStyle kJsonPaths = {"_-", quoteAsJson};

std::string keyPath(const PathStyle &style, std::string_view parent, std::string_view key) {
  if (!isPlainKey(style, key)) return fmt::format("{}[{}]", parent, style.quote(key));
  return parent.empty() ? std::string(key) : fmt::format("{}.{}", parent, key);
}

std::string indexPath(std::string_view parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

void failAt(std::string path, std::string problem) {
  throw JsonError{std::move(path), std::move(problem)};
}

template <class Json>
BasicJsonNode<Json> member(const BasicJsonNode<Json> &object, std::string_view key) {
  std::string path = keyPath(*object.style, object.path, key);
  const auto it = object->find(std::string(key));
  return {it == object->end() ? nullptr : &*it, std::move(path), object.style};
}

template <class Json>
BasicJsonNode<Json> element(const BasicJsonNode<Json> &array, std::size_t index) {
  return {&(*array)[index], indexPath(array.path, index), array.style};
}

template <class Json> void expectObject(const BasicJsonNode<Json> &n) {
  if (!n->is_object()) failAt(n, "must be an object, got " + describeJson(*n));
}

template <class Json> void expectArray(const BasicJsonNode<Json> &n) {
  if (!n->is_array()) failAt(n, "must be an array, got " + describeJson(*n));
}

void checkFields(const JsonNode &object, FieldNames allowed, const FieldCheck &check) {
  expectObject(object);
  auto contains = [](FieldNames set, std::string_view key) {
    return std::find(set.begin(), set.end(), key) != set.end();
  };
  for (auto it = object->begin(); it != object->end(); ++it) {
    const std::string &key = it.key();
    if (contains(allowed, key)) continue;
    const std::string path = keyPath(*object.style, object.path, key);
    if (contains(check.otherVariants, key))
      failAt(path, fmt::format("does not apply to {}", check.variant));
    const std::string hint = spellingHint(key, allowed);
    if (check.unknown == UnknownField::HintAndList)
      failAt(path, fmt::format("unknown field{}; expected one of: {}", hint, joinNames(allowed)));
    failAt(path,
           "unknown field" +
               (hint.empty() ? fmt::format("; expected one of: {}", joinNames(allowed)) : hint));
  }
}

template <class Json> double numberValue(const BasicJsonNode<Json> &n) {
  if (!n->is_number()) failAt(n, "must be a number, got " + describeJson(*n));
  return n->template get<double>();
}

template <class Json> double readNumber(const BasicJsonNode<Json> &n) {
  const double v = numberValue(n);
  if (!std::isfinite(v)) failAt(n, fmt::format("must be a finite number, got {}", v));
  return v;
}

template <class Json> bool readBool(const BasicJsonNode<Json> &n) {
  if (!n->is_boolean()) failAt(n, "must be true or false, got " + describeJson(*n));
  return n->template get<bool>();
}

template <class Json> std::string readString(const BasicJsonNode<Json> &n) {
  if (!n->is_string()) failAt(n, "must be a string, got " + describeJson(*n));
  return n->template get<std::string>();
}

std::int64_t readInteger(const JsonNode &n) {
  if (n->is_number_unsigned()) {
    const std::uint64_t u = n->get<std::uint64_t>();
    return u > std::uint64_t(INT64_MAX) ? INT64_MAX : std::int64_t(u);
  }
  if (n->is_number_integer()) return n->get<std::int64_t>();
  if (n->is_number_float()) {
    const double v = n->get<double>();
    if (std::isfinite(v) && v == std::floor(v)) {
      if (v >= 9.2e18) return INT64_MAX;
      if (v <= -9.2e18) return INT64_MIN;
      return std::int64_t(v);
    }
  }
  failAt(n, "must be an integer, got " + describeJson(*n));
}

std::uint32_t readIntegerIn(const JsonNode &n, std::int64_t min, std::int64_t max) {
  const std::int64_t v = readInteger(n);
  if (v < min) failAt(n, fmt::format("must be ≥ {}, got {}", min, n->dump()));
  if (v > max) failAt(n, fmt::format("must be ≤ {}, got {}", max, n->dump()));
  return std::uint32_t(v);
}

Error fileError(const std::filesystem::path &file, std::string_view path,
                std::string_view problem) {
  const std::string name = file.string();
  return Error{oneLine(path.empty() ? fmt::format("{}: {}", name, problem)
                                    : fmt::format("{}: {}: {}", name, path, problem),
                       {.escape = true})};
}

std::string_view withoutExceptionId(std::string_view what) {
  if (!what.empty() && what[0] == '[') {
    const std::size_t end = what.find("] ");
    if (end != std::string_view::npos) what.remove_prefix(end + 2);
  }
  return what;
}

Result<void> readJsonText(std::string_view text, const std::filesystem::path &source,
                          const std::function<void(const JsonNode &root)> &read) {
  ParsePath parsePath;
  try {
    const OrderedJson json = OrderedJson::parse(
        text.begin(), text.end(),
        [&](int, OrderedJson::parse_event_t event, OrderedJson &parsed) {
          return parsePath.onEvent(event, parsed);
        },
        /*allow_exceptions=*/true, /*ignore_comments=*/true);
    read(JsonNode{&json, "", &kJsonPaths});
    return {};
  } catch (const JsonError &e) {
    return fileError(source, e.path, e.problem);
  } catch (const Error &e) {
    return e;
  } catch (const OrderedJson::parse_error &e) {
    return fileError(source, "", withoutExceptionId(e.what()));
  } catch (const OrderedJson::out_of_range &e) {
    // Number overflow while parsing (1e999): nlohmann gives no position, the parse path does.
    return fileError(source, parsePath.currentValuePath(),
                     fmt::format("not a finite number ({})", withoutExceptionId(e.what())));
  } catch (const std::exception &e) {
    return fileError(source, "", e.what());
  }
}

// The two document types the readers serve.
#define SL_JSON_READERS(Json)                                                                      \
  template BasicJsonNode<Json> member(const BasicJsonNode<Json> &, std::string_view);              \
  template BasicJsonNode<Json> element(const BasicJsonNode<Json> &, std::size_t);                  \
  template void expectObject(const BasicJsonNode<Json> &);                                         \
  template void expectArray(const BasicJsonNode<Json> &);                                          \
  template double numberValue(const BasicJsonNode<Json> &);                                        \
  template double readNumber(const BasicJsonNode<Json> &);                                         \
  template bool readBool(const BasicJsonNode<Json> &);                                             \
  template std::string readString(const BasicJsonNode<Json> &);
SL_JSON_READERS(nlohmann::json)
SL_JSON_READERS(nlohmann::ordered_json)
#undef SL_JSON_READERS

} // namespace sl
