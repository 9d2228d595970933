#pragma once
// How an error message names a JSON value it did not expect: "null", "true", "the string \"x\"",
// "an array of 2 elements", "an object", "1.5". Shared by the scene loader, the batch job parser
// and the glTF importer, so that all three phrase "must be …, got …" alike. Long strings and
// numbers are cut at 40 characters; invalid UTF-8 is replaced rather than thrown on.
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace sl {

template <class Json> std::string describeJson(const Json &j) {
  auto clip = [](std::string s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; };
  switch (j.type()) {
  case Json::value_t::null:
    return "null";
  case Json::value_t::boolean:
    return j.template get<bool>() ? "true" : "false";
  case Json::value_t::string:
    return "the string " + clip(j.dump(-1, ' ', false, Json::error_handler_t::replace));
  case Json::value_t::array:
    return fmt::format("an array of {} element{}", j.size(), j.size() == 1 ? "" : "s");
  case Json::value_t::object:
    return "an object";
  default:
    return clip(j.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
}

} // namespace sl
