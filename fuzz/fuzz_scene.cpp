// libFuzzer target: scene files (sl::parseScene). Any input must parse or fail with a one-line
// error; no crash, hang, or sanitizer report (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.h"
#include "io/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char *>(data), size);
  const sl::Result<sl::Scene> scene = sl::parseScene(text, "fuzz.json");
  if (!scene.ok()) sl::fuzz::checkError(scene.error(), "fuzz.json");
  return 0;
}
