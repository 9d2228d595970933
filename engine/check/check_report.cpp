#include "check/check_report.h"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace sl {

namespace {

using Json = nlohmann::ordered_json;

std::string formatVec(const glm::vec3 &v) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.r, v.g, v.b);
}

float largest(const glm::vec3 &v) { return std::max({v.r, v.g, v.b}); }

// What the comparison (or, without one, the value rules) found, in a few words.
std::string outcome(const MethodCheck &m, const CheckOptions &o) {
  if (m.compared)
    return fmt::format("max err {:.3g} ({} of {} above {:.2g})", m.maxError, m.aboveTolerance,
                       m.comparedPixels, m.tolerance);
  if (o.exactValue)
    return fmt::format("exact {:g}: {} of {} differ", *o.exactValue, m.notExact, m.scan.covered);
  return fmt::format("not compared{}; max {:.3g} (bound {:.3g})",
                     m.notCompared.empty() ? "" : " (" + m.notCompared + ")", m.maxValue,
                     largest(m.bound));
}

// A float as the shortest decimal that reads back as it (0.002, not 0.0020000000949949026).
Json number(float v) {
  return std::isfinite(v) ? Json(std::strtod(fmt::format("{}", v).c_str(), nullptr))
                          : Json(nullptr);
}

Json vec3(const glm::vec3 &v) { return Json::array({number(v.r), number(v.g), number(v.b)}); }

// The comparison's fields, null when it did not run.
void addComparison(Json &j, const MethodCheck &m) {
  auto ifCompared = [&](Json value) { return m.compared ? value : Json(nullptr); };
  j["compared"] = m.compared;
  j["tolerance"] = ifCompared(number(m.tolerance));
  j["compared_pixels"] = ifCompared(m.comparedPixels);
  j["not_compared"] = m.compared || m.notCompared.empty() ? Json(nullptr) : Json(m.notCompared);
  j["masked_pixels"] = ifCompared(m.maskedPixels);
  j["shadow_band_pixels"] = ifCompared(m.shadowBandPixels);
  j["coverage_diff"] = ifCompared(m.coverageDiff);
  j["above_tolerance"] = ifCompared(m.aboveTolerance);
  j["max_error"] = ifCompared(number(m.maxError));
  j["p999_error"] = ifCompared(number(m.p999Error));
  j["raw_max_error"] = ifCompared(number(m.rawMaxError));
}

} // namespace

std::string describe(const MethodCheck &m, const CheckOptions &o) {
  std::string line =
      fmt::format("{:<7} {}  {}", toString(m.method), m.passed() ? "PASS" : "FAIL", outcome(m, o));
  for (std::size_t i = 0; i < m.failures.size(); ++i)
    line += (i == 0 ? " -- " : "; ") + m.failures[i];
  return line;
}

std::string describeDetails(const MethodCheck &m, const CheckOptions &o) {
  std::string line =
      fmt::format("nan {} inf {} neg {} over-bound {} (max {:.6g}, bound {})", m.scan.nan,
                  m.scan.inf, m.scan.negative, m.aboveBound, m.maxValue, formatVec(m.bound));
  if (o.exactValue) line += fmt::format(" not-exact {}", m.notExact);
  if (m.compared)
    line +=
        fmt::format("; raw max err {:.3g}, p99.9 {:.3g}, {} masked ({} in the shadow band), "
                    "coverage diff {}",
                    m.rawMaxError, m.p999Error, m.maskedPixels, m.shadowBandPixels, m.coverageDiff);
  if (m.worst)
    line += fmt::format("; worst ({},{}) gpu {}", m.worst->pixel.x, m.worst->pixel.y,
                        formatVec(m.worst->gpu)) +
            (m.compared ? fmt::format(" ref {} error {:.3g}", formatVec(m.worst->reference),
                                      m.worst->error)
                        : "");
  return line;
}

std::string knownIssue(const HardCase *hardCase, const MethodCheck &m) {
  return hardCase && !m.passed() && hardCase->knownToFail(m.method) ? hardCase->knownIssue
                                                                    : std::string();
}

Json checkJson(const MethodCheck &m, const CheckOptions &o, const std::string &knownIssue) {
  Json j;
  j["method"] = toString(m.method);
  j["passed"] = m.passed();
  j["failures"] = m.failures;
  j["known_issue"] = knownIssue.empty() ? Json(nullptr) : Json(knownIssue);
  j["nan"] = m.scan.nan;
  j["inf"] = m.scan.inf;
  j["negative"] = m.scan.negative;
  j["above_bound"] = m.aboveBound;
  j["bound"] = vec3(m.bound);
  j["max_value"] = number(m.maxValue);
  j["not_exact"] = o.exactValue ? Json(m.notExact) : Json(nullptr);
  addComparison(j, m);
  j["worst"] = nullptr;
  if (m.worst)
    j["worst"] = {{"pixel", {m.worst->pixel.x, m.worst->pixel.y}},
                  {"gpu", vec3(m.worst->gpu)},
                  {"reference", m.compared ? vec3(m.worst->reference) : Json(nullptr)},
                  {"error", number(m.worst->error)}};
  return j;
}

Json sceneCheckJson(const std::string &path, const CheckResult &result, const CheckOptions &o,
                    const HardCase *hardCase) {
  Json methods = Json::array();
  for (const MethodCheck &m : result.methods)
    methods.push_back(checkJson(m, o, knownIssue(hardCase, m)));
  return {{"scene", path}, {"passed", result.passed()}, {"methods", std::move(methods)}};
}

Json checkReportJson(const Json &scenes) {
  std::size_t passed = 0, failed = 0;
  for (const Json &scene : scenes)
    for (const Json &m : scene["methods"]) ++(m["passed"].get<bool>() ? passed : failed);
  return {{"passed", failed == 0},
          {"summary", {{"passed", passed}, {"failed", failed}}},
          {"scenes", scenes}};
}

} // namespace sl
