#pragma once
// The one naming style of every JSON document the CLI writes (compare --json, check --json, the
// batch summary): keys in snake_case, lower-case letters, digits and '_'.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sl::test {

// The path of every key in `j`, at any depth, that is not snake_case ("worst.maxAbs").
template <class Json>
std::vector<std::string> keysNotSnakeCase(const Json &j, const std::string &path = "") {
  std::vector<std::string> bad;
  auto add = [&bad](const std::vector<std::string> &more) {
    bad.insert(bad.end(), more.begin(), more.end());
  };
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string key = it.key(), here = path.empty() ? key : path + "." + key;
      const bool snake = !key.empty() && key.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                               "0123456789_") == std::string::npos;
      if (!snake) bad.push_back(here);
      add(keysNotSnakeCase(it.value(), here));
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      add(keysNotSnakeCase(j[i], path + "[" + std::to_string(i) + "]"));
  }
  return bad;
}

} // namespace sl::test
