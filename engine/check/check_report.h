#pragma once
// How a pipeline's check result (checker.h MethodCheck) is told: the short line `shadelab check`
// prints per scene and pipeline, the details `--verbose` adds below it, and the JSON object
// `check --json` holds for it. Each field a user can read is written here, once: a new field of
// MethodCheck goes into checkJson (and describeDetails), nowhere else.
#include <string>

#include <nlohmann/json.hpp>

#include "check/checker.h"

namespace sl {

// One short line (the method padded to 7 characters), e.g.
//   "phong   PASS  max err 0.0012 (0 of 3230 above 0.002)"
//   "gouraud FAIL  max err 0.339 (812 of 3230 above 0.002) -- 812 pixels above tolerance ..."
// "not compared (WHY); max 1.2 (bound 1.4)" replaces the error where no reference comparison ran
// (MethodCheck::notCompared says why), and
// "exact 0: 3 of 900 differ" where every pixel must equal CheckOptions::exactValue. A failure's
// reasons (MethodCheck::failures) follow " -- ", joined by "; ".
std::string describe(const MethodCheck &check, const CheckOptions &options);

// The rest, for --verbose: NaN/Inf/negative counts, the bound and the largest value, the error
// without the shift allowance and its 99.9th percentile, masked pixels (those in the shadow
// band), coverage differences and the worst pixel with its GPU and reference values, e.g.
//   "nan 0 inf 0 neg 0 over-bound 0 (max 1.19, bound 1.4); raw max err 0.00038, p99.9 0,
//    248 masked (0 in the shadow band), coverage diff 0; worst (47,17) gpu (..) ref (..)
//    error 0.0012"
std::string describeDetails(const MethodCheck &check, const CheckOptions &options);

// The reason `hardCase` gives for `check` failing on this device today (HardCase::knownIssue),
// or "" when the check passed, the scene is not a hard case or the failure is not a known one.
std::string knownIssue(const HardCase *hardCase, const MethodCheck &check);

// `check --json`, built only here: the document, one object per scene and one per pipeline. A
// pipeline's object holds every value of the two lines above, with snake_case keys: method,
// passed, failures[], known_issue (null unless knownIssue gives one), nan, inf, negative,
// above_bound, bound [r, g, b], max_value, not_exact (null without an exact value), compared,
// not_compared (why not, or null), tolerance, compared_pixels, masked_pixels,
// shadow_band_pixels, coverage_diff, above_tolerance, max_error, p999_error, raw_max_error (the
// comparison's fields are null when compared is false), worst
// {pixel [x, y], gpu, reference, error} (null when there is none). JSON has no infinity or NaN:
// a non-finite number is null (a NaN pixel's error is infinite).
nlohmann::ordered_json checkJson(const MethodCheck &check, const CheckOptions &options,
                                 const std::string &knownIssue = "");
// {scene: path, passed, methods: [checkJson of each pipeline]}
nlohmann::ordered_json sceneCheckJson(const std::string &path, const CheckResult &result,
                                      const CheckOptions &options, const HardCase *hardCase);
// {passed: every check passed, summary: {passed: N, failed: M} (pipelines), scenes: [...]}
nlohmann::ordered_json checkReportJson(const nlohmann::ordered_json &scenes);

} // namespace sl
