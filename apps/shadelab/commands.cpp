#include "apps/shadelab/commands.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "io/scene_loader.h"
#include "io/scene_overrides.h"

namespace sl::app {

namespace {

// WIDTHxHEIGHT, each in 1..kMaxImageExtent.
Result<glm::uvec2> parseSize(const std::string &text) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    return Error{fmt::format("expected WIDTHxHEIGHT, got '{}'", text)};
  if (w < 1 || h < 1 || w > kMaxImageExtent || h > kMaxImageExtent)
    return Error{fmt::format("{}x{} is outside 1..{} in each dimension", w, h, kMaxImageExtent)};
  return glm::uvec2(w, h);
}

Result<std::optional<ShadingMethod>> parseShading(const std::string &name) {
  if (name.empty()) return std::optional<ShadingMethod>();
  const std::optional<ShadingMethod> method = parseShadingMethod(name);
  if (!method) return Error{fmt::format("unknown method '{}' (flat, gouraud, phong)", name)};
  return method;
}

// CLI11 names the option already ("render: -D: TEXT: column 9: ..."): the message without its
// "-D ".
Result<void> checkOverride(const std::string &text) {
  Result<SceneOverride> parsed = parseOverride(text);
  if (parsed) return {};
  return Error{parsed.error().message.substr(3)};
}

// STOPS: a finite number in [-kMaxExposureStops, kMaxExposureStops].
Result<float> parseExposure(const std::string &text) {
  char *end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(std::abs(v) <= kMaxExposureStops))
    return Error{fmt::format("expected a number of stops in [{}, {}], got '{}'", -kMaxExposureStops,
                             kMaxExposureStops, text)};
  return float(v);
}

Result<Tonemap> parseTonemapOption(const std::string &name) {
  if (const std::optional<Tonemap> t = parseTonemap(name)) return *t;
  return Error{fmt::format("unknown tonemap '{}'{} (none, reinhard, aces, neutral)", name,
                           tonemapSpellingHint(name))};
}

// A check that runs `parse` on the value while the line is parsed, so that a bad value is a usage
// error (exit 2) named by its option, before the command runs.
template <class T> CLI::Validator checkedBy(Result<T> (*parse)(const std::string &)) {
  return CLI::Validator(
      [parse](std::string &text) {
        const Result<T> parsed = parse(text);
        return parsed ? std::string() : parsed.error().message;
      },
      "");
}

} // namespace

void addDeviceOptions(CLI::App &cmd, DeviceOptions &o) {
  cmd.add_option("--device", o.device,
                 "Vulkan device: index or part of the name (see `shadelab info`); default: "
                 "$SHADELAB_DEVICE, else discrete > integrated > CPU");
  cmd.add_flag("--validation", o.validation,
               "enable VK_LAYER_KHRONOS_validation (also SHADELAB_VALIDATION=1)");
}

ContextOptions contextOptions(const DeviceOptions &o) {
  return {.validation = o.validation, .device = o.device};
}

void addSceneArgument(CLI::App &cmd, std::string &scene, const std::string &help) {
  cmd.add_option("scene", scene, help)->required();
}

void addAssetRootOption(CLI::App &cmd, std::string &assetRoot) {
  cmd.add_option("--asset-root", assetRoot,
                 "folder that glTF models may read their buffers and images from (default: each "
                 "model's own folder; docs/gltf.md)");
}

void addOverrideOption(CLI::App &cmd, std::vector<std::string> &overrides) {
  cmd.add_option(
         "-D", overrides,
         "change the scene file: PATH=VALUE, where PATH is field names joined by '.', "
         "array elements [n] and other keys [\"key\"] (lights[1].diffuse, "
         "materials[\"red.1\"].shininess) and VALUE is JSON ([1,0,0], 4, '\"flat\"'); "
         "may be given many times, applied in order (batch: after each job's own overrides); "
         "docs/scene-format.md \"Overrides\"")
      ->type_name("PATH=VALUE")
      ->allow_extra_args(false)
      ->check(checkedBy(checkOverride));
}

LoadOptions loadOptions(const std::string &assetRoot, const std::vector<std::string> &overrides) {
  return LoadOptions{assetRoot, overrides};
}

void addOutputOption(CLI::App &cmd, std::string &output, const std::string &help) {
  cmd.add_option("-o,--output", output, help)->required();
}

void addOutputSizeOption(CLI::App &cmd, std::string &size) {
  cmd.add_option("--size", size, "override the output size, WIDTHxHEIGHT")->check(sizeValidator());
}

void addLinearFlag(CLI::App &cmd, bool &linear) {
  cmd.add_flag("--linear", linear,
               "8-bit outputs hold the clamped linear values, not sRGB-encoded");
}

void addShadingOption(CLI::App &cmd, std::string &shading, const std::string &help) {
  cmd.add_option("--shading", shading, help)->check(checkedBy(parseShading));
}

void addSamplesOption(CLI::App &cmd, int &samples, const std::string &help) {
  cmd.add_option("--samples", samples, help)->check(CLI::Range(1, 64));
}

void addDisplayOptions(CLI::App &cmd, DisplayOptions &o) {
  cmd.add_option("--exposure", o.exposure,
                 "8-bit outputs and the window: scale linear values by 2^STOPS before the tonemap "
                 "(overrides output.exposure; float outputs keep linear values)")
      ->check(checkedBy(parseExposure));
  cmd.add_option("--tonemap", o.tonemap,
                 "8-bit outputs and the window: none (clamp, the default), reinhard, aces or "
                 "neutral (Khronos PBR Neutral); overrides output.tonemap (docs/display.md)")
      ->check(checkedBy(parseTonemapOption));
}

std::optional<float> exposureOption(const DisplayOptions &o) {
  if (o.exposure.empty()) return std::nullopt;
  return *parseExposure(o.exposure); // checked while the line was parsed
}

std::optional<Tonemap> tonemapOption(const DisplayOptions &o) {
  if (o.tonemap.empty()) return std::nullopt;
  return *parseTonemapOption(o.tonemap);
}

void applyDisplayOptions(const DisplayOptions &o, Output &output) {
  if (const std::optional<float> e = exposureOption(o)) output.exposure = *e;
  if (const std::optional<Tonemap> t = tonemapOption(o)) output.tonemap = *t;
}

CLI::Validator finiteNumber(bool allowZero) {
  return CLI::Validator(
      [allowZero](std::string &text) -> std::string {
        char *end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0 || (v == 0 && !allowZero))
          return fmt::format("expected a {} number, got '{}'",
                             allowZero ? "non-negative" : "positive", text);
        return "";
      },
      allowZero ? ">=0" : ">0");
}

CLI::Validator sizeValidator() { return checkedBy(parseSize); }

Result<void> applySize(const std::string &text, Output &output) {
  if (text.empty()) return {};
  const Result<glm::uvec2> size = parseSize(text);
  if (!size) return Error{"--size: " + size.error().message};
  output.width = size.value().x;
  output.height = size.value().y;
  return {};
}

Result<std::optional<ShadingMethod>> parseShadingOption(const std::string &name) {
  Result<std::optional<ShadingMethod>> method = parseShading(name);
  if (!method) return Error{"--shading: " + method.error().message};
  return method;
}

int fail(const std::string &message) {
  std::fprintf(stderr, "shadelab: error: %s\n", message.c_str());
  return kExitFailure;
}

int failUsage(const std::string &message) {
  fail(message);
  return kExitUsage;
}

int unlessValidationFailed(std::uint32_t validationMessages, int status) {
  if (validationMessages > 0)
    return fail(fmt::format("{} Vulkan validation messages (see above)", validationMessages));
  return status;
}

} // namespace sl::app
