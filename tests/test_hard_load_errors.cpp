// The hard-case suite, load-time errors: degenerate and overflowing values the loader rejects,
// so that the renderers never see them.
#include <string>

#include "hard_cases.h"

namespace sl::test {
namespace {

// --- load-time errors: what the renderers must never see -----------------------------------------

std::string loadError(const std::string &json) {
  Result<Scene> s = parseScene(json, "inline.json");
  EXPECT_FALSE(s.ok()) << json;
  return s.ok() ? "" : s.error().message;
}

TEST(LoadTime, ZeroLengthOverflowingAndDegenerateValuesAreErrors) {
  EXPECT_EQ(loadError(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [0, -0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  // 1e-46 is below the smallest float denormal: it becomes 0 when stored, so it is zero-length.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [1e-46, 0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  // JSON cannot spell NaN; the nearest thing is a number that overflows a double.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [1e999, 0, 0]}]})")
                .rfind("inline.json: lights[0].direction[0]: not a finite number", 0),
            0u);
  EXPECT_NE(loadError(R"({"lights": [{"type": "spot", "direction": [NaN, 0, 0]}]})"), "");
  EXPECT_NE(loadError(R"({"lights": [{"type": "point", "position": [1e39, 0, 0]}]})")
                .find("out of range of a 32-bit float"),
            std::string::npos);
  EXPECT_EQ(loadError(R"({"lights": [{"type": "point", "attenuation": [0, 0, 0]}]})"),
            "inline.json: lights[0].attenuation: a + b + c must be > 0");
  // a + b + c > 0 in double but 0 as floats: rejected too.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "point", "attenuation": [0, 0, 1e-46]}]})"),
            "inline.json: lights[0].attenuation: a + b + c must be > 0");
  EXPECT_NE(loadError(R"({"lights": [{"type": "spot", "cutoff": 180.001}]})"), "");
  EXPECT_NE(loadError(R"({"materials": {"m": {"shininess": -1}}})"), "");
  EXPECT_NE(loadError(R"({"objects": [{"mesh": {"type": "sphere"}, "scale": [1, 0, 1]}]})"), "");
  EXPECT_NE(loadError(R"({"objects": [{"mesh": {"type": "sphere"}, "scale": [1, 1e-7, 1]}]})"), "");
  // The extremes the hard cases use load.
  EXPECT_TRUE(parseScene(R"({"lights": [{"type": "spot", "direction": [1e-30, 0, 0],
                                          "cutoff": 180, "attenuation": [0, 0, 1]}],
                             "objects": [{"mesh": {"type": "sphere"}, "scale": [1e-6, 1e6, -1]}]})",
                         "inline.json")
                  .ok());
}

} // namespace
} // namespace sl::test
