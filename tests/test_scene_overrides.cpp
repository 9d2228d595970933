// -D PATH=VALUE (io/scene_overrides.h, docs/scene-format.md "Overrides"): the path grammar and its
// one-line errors with the column, every JSON type as a value, missing elements and fields, and
// the loader's own messages for what it rejects. The truth for "applies like an edit of the file"
// is the same edit written into the file's text by hand.
#include "io/scene_overrides.h"

#include <gtest/gtest.h>

#include <span>
#include <string>
#include <vector>

#include "io/gltf_scene.h"
#include "io/scene_loader.h"
#include "io/scene_writer.h"

namespace sl {
namespace {

using Json = nlohmann::ordered_json;

const std::filesystem::path kFile = "scenes/s.json";

// Two lights, two materials (one with a dot in its name), no output section.
constexpr std::string_view kScene = R"({
  "camera": {"position": [0, 1, 4], "target": [0, 0, 0]},
  "lights": [{"type": "ambient", "ambient": [0.1, 0.1, 0.1]},
             {"type": "point", "position": [2, 3, 4], "diffuse": [1, 1, 1]}],
  "materials": {"red.1": {"diffuse": [1, 0, 0], "shininess": 16}, "floor": {"diffuse": [0.5, 0.5, 0.5]}},
  "objects": [{"material": "red.1", "mesh": {"type": "sphere", "radius": 1}}]
})";

std::string overrideError(std::string_view text) {
  Result<SceneOverride> o = parseOverride(text);
  return o ? std::string("(parsed)") : o.error().message;
}

// The steps of a parsed path, written back as "key" and "[n]" tokens joined by spaces.
std::string stepsOf(std::string_view text) {
  Result<SceneOverride> o = parseOverride(text);
  if (!o) return o.error().message;
  std::string out;
  for (const OverrideStep &s : o->steps)
    out += (out.empty() ? "" : " ") + (s.index ? "[" + std::to_string(*s.index) + "]" : s.key);
  return out;
}

// The scene document `text` with `overrides` applied, or the error.
std::string applied(std::string_view text, const std::vector<std::string> &overrides) {
  Result<std::vector<SceneOverride>> parsed = parseOverrides(overrides);
  if (!parsed) return parsed.error().message;
  Json doc = Json::parse(text);
  if (Result<void> ok = applyOverrides(doc, *parsed, kFile); !ok) return ok.error().message;
  return doc.dump();
}

Result<Scene> loadWith(std::string_view text, const std::vector<std::string> &overrides) {
  return parseScene(text, kFile, LoadOptions{{}, overrides});
}

std::string errorOf(const Result<Scene> &r) { return r ? "(loaded)" : r.error().message; }

// What the scene writer makes of a loaded scene: equal texts, equal scenes.
std::string written(const Result<Scene> &r) {
  if (!r) return r.error().message;
  Result<std::string> text = sceneToJson(r.value(), kFile);
  return text ? *text : text.error().message;
}

std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(SceneOverrides, PathsAreFieldsIndicesAndQuotedKeys) {
  EXPECT_EQ(stepsOf("output.samples=4"), "output samples");
  EXPECT_EQ(stepsOf("lights[1].diffuse=[1,0,0]"), "lights [1] diffuse");
  EXPECT_EQ(stepsOf("lights[1].attenuation[2]=0.5"), "lights [1] attenuation [2]");
  EXPECT_EQ(stepsOf(R"(materials["red.1"].shininess=8)"), "materials red.1 shininess");
  EXPECT_EQ(stepsOf(R"(["camera"].fov_y=30)"), "camera fov_y");
  EXPECT_EQ(stepsOf("a_b-c.D9=1"), "a_b-c D9");
  // Inside the quotes, JSON's escapes; '=', '.', '[' and ']' are part of the key.
  EXPECT_EQ(stepsOf(R"(materials["a=b.c[0]"].x=1)"), "materials a=b.c[0] x");
  EXPECT_EQ(stepsOf(R"(materials["q\"uote\\d \u00e9"].x=1)"), "materials q\"uote\\d \xc3\xa9 x");
  // The path as the loader spells it: plain keys plain, others quoted, whatever the input used.
  Result<SceneOverride> o = parseOverride(R"(["materials"]["red.1"]["shininess"]=8)");
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->path, R"(materials["red.1"].shininess)");
  EXPECT_EQ(o->pathText, R"(["materials"]["red.1"]["shininess"])");
  EXPECT_EQ(o->value, Json(8));
  // The first '=' outside quotes ends the path; the value may hold more.
  o = parseOverride(R"(comment="a=b")");
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->value, Json("a=b"));
}

TEST(SceneOverrides, BadSyntaxIsOneLineNamingTheOverrideAndTheColumn) {
  const std::pair<std::string_view, std::string_view> cases[] = {
      {"lights[1.diffuse=1",
       "-D lights[1.diffuse=1: column 9: expected ']' after the index, got '.'"},
      {"a..b=1", "-D a..b=1: column 3: expected a field name (letters, digits, _ and -; any other "
                 "key as [\"key\"]), got '.'"},
      {"=1", "-D =1: column 1: expected a field name (letters, digits, _ and -; any other key as "
             "[\"key\"]), got '='"},
      {"a b=1", "-D a b=1: column 2: expected '.', '[' or '=', got ' '"},
      {"a[0]b=1", "-D a[0]b=1: column 5: expected '.', '[' or '=', got 'b'"},
      {"a[-1]=1", "-D a[-1]=1: column 3: expected an index (0, 1, ...) or a quoted key [\"key\"] "
                  "after '[', got '-'"},
      {"a[99999999999999999999]=1",
       "-D a[99999999999999999999]=1: column 3: the index is too large"},
      {R"(a["x]=1)", R"(-D a["x]=1: column 3: the quoted key has no closing '"')"},
      {R"(a["x"=1)", R"(-D a["x"=1: column 6: expected ']' after the quoted key, got '=')"},
      {"output.samples", "-D output.samples: column 15: expected '=' and a JSON value"},
      {"output.samples=", "-D output.samples=: column 16: expected a JSON value after '='"},
      {"a\tb=1", "-D a\\tb=1: column 2: expected '.', '[' or '=', got '\\t'"},
  };
  for (const auto &[text, message] : cases) EXPECT_EQ(overrideError(text), message) << text;
  // An escape JSON does not have: the parser's words, at the opening quote.
  EXPECT_EQ(overrideError(R"(a["\q"]=1)")
                .rfind(R"(-D a["\q"]=1: column 3: the quoted key is not a JSON string ()", 0),
            0)
      << overrideError(R"(a["\q"]=1)");
}

TEST(SceneOverrides, AValueThatIsNotJsonSaysSoAndSuggestsQuotesForAWord) {
  EXPECT_EQ(overrideError("output.shading=flat"),
            "-D output.shading=flat: value: parse error at line 1, column 2: syntax error while "
            "parsing value - invalid literal; last read: 'fl' (a string is written in quotes: -D "
            "'output.shading=\"flat\"')");
  EXPECT_EQ(overrideError("lights[0].diffuse=[1,0,"),
            "-D lights[0].diffuse=[1,0,: value: parse error at line 1, column 6: syntax error "
            "while parsing value - unexpected end of input; expected '[', '{', or a literal");
  // As in a scene file: duplicate keys and overflowing numbers are errors with their path.
  EXPECT_EQ(overrideError(R"(camera={"fov_y": 1, "fov_y": 2})"),
            R"(-D camera={"fov_y": 1, "fov_y": 2}: value: fov_y: duplicate field)");
  EXPECT_EQ(overrideError("camera.fov_y=1e999"),
            "-D camera.fov_y=1e999: value: not a finite number (number overflow parsing '1e999')");
}

TEST(SceneOverrides, EveryJsonTypeReplacesTheValue) {
  const std::string_view doc = R"({"output": {"width": 5}, "lights": [{"a": 1}, {"b": 2}]})";
  const std::pair<std::string, std::string_view> cases[] = {
      {"output.width=null", R"({"output":{"width":null},"lights":[{"a":1},{"b":2}]})"},
      {"output.width=true", R"({"output":{"width":true},"lights":[{"a":1},{"b":2}]})"},
      {"output.width=false", R"({"output":{"width":false},"lights":[{"a":1},{"b":2}]})"},
      {"output.width=7", R"({"output":{"width":7},"lights":[{"a":1},{"b":2}]})"},
      {"output.width=-2.5e-3", R"({"output":{"width":-0.0025},"lights":[{"a":1},{"b":2}]})"},
      {R"(output.width="x\ty")", R"({"output":{"width":"x\ty"},"lights":[{"a":1},{"b":2}]})"},
      {"output.width=[1, [2], {}]",
       R"({"output":{"width":[1,[2],{}]},"lights":[{"a":1},{"b":2}]})"},
      // An object replaces the whole value: it is not merged.
      {R"(lights[1]={"c": 3})", R"({"output":{"width":5},"lights":[{"a":1},{"c":3}]})"},
      {"output={}", R"({"output":{},"lights":[{"a":1},{"b":2}]})"},
      {"lights=[]", R"({"output":{"width":5},"lights":[]})"},
      // A field the object lacks is added at its end; so is a top-level section.
      {"output.samples=4", R"({"output":{"width":5,"samples":4},"lights":[{"a":1},{"b":2}]})"},
      {"camera.fov_y=30",
       R"({"output":{"width":5},"lights":[{"a":1},{"b":2}],"camera":{"fov_y":30}})"},
  };
  for (const auto &[o, expected] : cases) EXPECT_EQ(applied(doc, {o}), expected) << o;
  // In order: a later override sees what an earlier one made.
  EXPECT_EQ(applied(doc, {"lights[0]={\"x\": [0, 0]}", "lights[0].x[1]=9", "output.width=6"}),
            R"({"output":{"width":6},"lights":[{"x":[0,9]},{"b":2}]})");
}

// Each case: the document, one override, the message.
struct ApplyCase {
  std::string_view doc, override, message;
};

void expectApplyErrors(std::span<const ApplyCase> cases) {
  for (const ApplyCase &c : cases)
    EXPECT_EQ(applied(c.doc, {std::string(c.override)}), c.message) << c.override;
}

TEST(SceneOverrides, AnElementThatDoesNotExistIsAnErrorNotAnAppend) {
  const std::string_view doc = R"({"lights": [{"d": [1, 2, 3]}, {}, {}], "objects": []})";
  const ApplyCase cases[] = {
      {doc, "lights[3].d=[1,0,0]",
       "-D lights[3].d: scenes/s.json: lights[3]: the scene has 3 lights (lights[0] … "
       "lights[2]); -D does not append"},
      {doc, "lights[0].d[3]=1",
       "-D lights[0].d[3]: scenes/s.json: lights[0].d[3]: lights[0].d has 3 elements "
       "(lights[0].d[0] … lights[0].d[2]); -D does not append"},
      {doc, "objects[0]={}",
       "-D objects[0]: scenes/s.json: objects[0]: the scene has no objects; -D does not append"},
      {R"({"lights": [{}]})", "lights[1]={}",
       "-D lights[1]: scenes/s.json: lights[1]: the scene has 1 light (lights[0]); -D does not "
       "append"},
      {"{}", "lights[0].diffuse=[1,1,1]",
       "-D lights[0].diffuse: scenes/s.json: lights: the scene has no lights; -D does not append"},
  };
  expectApplyErrors(cases);
}

TEST(SceneOverrides, OnlyTheLastStepMayBeMissing) {
  const ApplyCase cases[] = {
      {kScene, "materials.red.shininess=8",
       "-D materials.red.shininess: scenes/s.json: materials.red: no material 'red'; did you "
       "mean 'red.1'?"},
      {kScene, "lights[1].shadows.bias=2",
       "-D lights[1].shadows.bias: scenes/s.json: lights[1].shadows: not in the file; only the "
       "last step of a -D path may be missing (set lights[1].shadows as a whole)"},
      {kScene, "camera.fov_y.x=1",
       "-D camera.fov_y.x: scenes/s.json: camera.fov_y: not in the file; only the last step of "
       "a -D path may be missing (set camera.fov_y as a whole)"},
      {kScene, "lights.diffuse=[1,1,1]",
       "-D lights.diffuse: scenes/s.json: lights: is an array of 2 elements, so it has no field "
       "'diffuse'"},
      {kScene, "camera[0]=1",
       "-D camera[0]: scenes/s.json: camera: is an object, so it has no element [0]"},
      {kScene, "lights[1].position.x=1",
       "-D lights[1].position.x: scenes/s.json: lights[1].position: is an array of 3 elements, "
       "so it has no field 'x'"},
  };
  expectApplyErrors(cases);
}

TEST(SceneOverrides, LoadsAsTheSameEditWrittenIntoTheFile) {
  const std::string file(kScene);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"lights[1].diffuse=[1,0,0]"},
       replaced(file, R"("diffuse": [1, 1, 1])", R"("diffuse": [1, 0, 0])")},
      {{R"(materials["red.1"].shininess=8)"},
       replaced(file, R"("shininess": 16)", R"("shininess": 8)")},
      {{"output.samples=4"},
       replaced(file, R"("lights")", R"("output": {"samples": 4}, "lights")")},
      {{R"(objects[0].mesh={"type": "cube"})", "camera.fov_y=30"},
       replaced(replaced(file, R"({"type": "sphere", "radius": 1})", R"({"type": "cube"})"),
                R"("target": [0, 0, 0])", R"("target": [0, 0, 0], "fov_y": 30)")},
  };
  for (const auto &[overrides, edited] : cases) {
    const std::string expected = written(parseScene(edited, kFile));
    EXPECT_EQ(written(loadWith(kScene, overrides)), expected) << overrides.front();
    EXPECT_NE(written(loadWith(kScene, {})), expected) << overrides.front();
  }
}

TEST(SceneOverrides, WhatTheLoaderRejectsIsItsOwnMessageNamingTheOverride) {
  // The truth: the loader's message for the same value written into the file.
  const std::string file(kScene);
  const std::string inFile = errorOf(
      parseScene(replaced(file, R"("lights")", R"("output": {"samples": 100}, "lights")"), kFile));
  EXPECT_EQ(inFile, "scenes/s.json: output.samples: must be ≤ 64, got 100");
  EXPECT_EQ(errorOf(loadWith(kScene, {"output.samples=100"})), "-D output.samples: " + inFile);
  // A problem beneath what an override set names it, and so does one above it.
  EXPECT_EQ(errorOf(loadWith(kScene, {"camera.fov_y=30", "lights[1]={\"type\": \"spot\", "
                                                         "\"cutof\": 10}"})),
            "-D lights[1]: scenes/s.json: lights[1].cutof: unknown field; did you mean 'cutoff'?");
  EXPECT_EQ(errorOf(loadWith(kScene, {"ouput.samples=4"})),
            "-D ouput.samples: scenes/s.json: ouput: unknown field; did you mean 'output'?");
  // A problem elsewhere that an override caused: every override is named.
  EXPECT_EQ(errorOf(loadWith(kScene, {"camera.position=[0,0,0]", "output.samples=2"})),
            "with -D camera.position, -D output.samples: scenes/s.json: camera.target: must "
            "differ from camera.position");
  // A bad override given to the loader directly (not through the command line's check).
  EXPECT_EQ(errorOf(loadWith(kScene, {"lights[x]=1"})),
            "-D lights[x]=1: column 8: expected an index (0, 1, ...) or a quoted key [\"key\"] "
            "after '[', got 'x'");
}

TEST(SceneOverrides, AGltfModelIsNotAScene) {
  // Checked before the file is read: the model need not exist.
  Result<Scene> r = loadSceneOrModel("models/m.glb", std::nullopt, LoadOptions{{}, {"x=1"}});
  EXPECT_EQ(errorOf(r), "models/m.glb: -D applies to scene files, and this is a glTF model "
                        "(place it in a scene with \"mesh\": {\"type\": \"gltf\", \"path\": ...} "
                        "to override its scene)");
  // A scene file that places a model takes them.
  const std::filesystem::path box = std::filesystem::path(SHADELAB_TEST_DATA_DIR) /
                                    "gltf/assimp/BoxTextured-glTF-Binary/BoxTextured.glb";
  const std::string placing =
      R"({"objects": [{"mesh": {"type": "gltf", "path": )" + Json(box.string()).dump() + "}}]}";
  Result<Scene> placed = loadWith(placing, {"camera.fov_y=30"});
  ASSERT_TRUE(placed) << placed.error().message;
  EXPECT_EQ(placed->camera.fovYDegrees, 30.0f);
  EXPECT_FALSE(placed->objects.empty());
}

} // namespace
} // namespace sl
