#include "view/viewer_state.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "core/log.h"
#include "io/scene_writer.h"

namespace sl {

namespace fs = std::filesystem;

void connectPanel(ViewerState &s) {
  s.panel.scene = &s.scene;
  s.panel.lightOn = &s.lightOn;
  s.panel.shading = &s.shading;
  s.panel.shininessEdited = &s.shininessEdited;
}

FrameOptions viewFrameOptions(const ViewerState &s, std::optional<ShadingMethod> shading,
                              bool readback) {
  return {.shading = shading, .readback = readback, .shininessAtRunTimeFor = s.shininessEdited};
}

bool editShininess(ViewerState &s, std::string_view name, float shininess) {
  for (std::size_t i = 0; i < s.scene.materials.size(); ++i)
    if (s.scene.materials[i].name == name) {
      s.scene.materials[i].shininess = std::max(shininess, 0.0f);
      s.shininessEdited[i] = 1;
      return true;
    }
  return false;
}

Scene frameScene(const ViewerState &s) {
  Scene drawn = s.scene;
  for (std::size_t i = 0; i < drawn.lights.size(); ++i)
    if (!s.lightOn[i])
      drawn.lights[i].ambient = drawn.lights[i].diffuse = drawn.lights[i].specular =
          glm::vec3(0.0f);
  return drawn;
}

Scene savedScene(const ViewerState &s) {
  Scene saved = s.scene;
  saved.lights.clear();
  for (std::size_t i = 0; i < s.scene.lights.size(); ++i)
    if (s.lightOn[i]) saved.lights.push_back(s.scene.lights[i]);
  return saved;
}

void saveEdited(ViewerState &s) {
  Result<fs::path> saved = saveEditedScene(savedScene(s));
  if (!saved) {
    s.panel.status = saved.error().message;
    log::write(log::Level::Error, "viewer: " + saved.error().message);
    if (s.scripted) s.failure = saved.error();
    return;
  }
  s.panel.status = "saved " + saved->string();
  log::write(log::Level::Info, "viewer: saved the scene to " + saved->string());
}

void handleKey(ViewerState &s, std::string_view key, VkExtent2D frame) {
  if (key == "1")
    s.shading = ShadingMethod::Flat;
  else if (key == "2")
    s.shading = ShadingMethod::Gouraud;
  else if (key == "3")
    s.shading = ShadingMethod::Phong;
  else if (key == "4")
    s.split = !s.split;
  else if (key == "r")
    s.scene.camera = s.initialCamera;
  else if (key == "f") {
    if (!s.bounds) s.bounds = sceneBounds(s.scene);
    frameCamera(s.scene.camera, *s.bounds, float(frame.width) / float(std::max(frame.height, 1u)));
  } else if (key == "p") {
    const std::string stem = s.scene.source.empty() ? "scene" : s.scene.source.stem().string();
    s.pendingScreenshots.push_back(fmt::format("{}-view-{}.png", stem, ++s.screenshotCounter));
  } else if (key == "h")
    s.showUi = !s.showUi;
  else if (key == "ctrl+s")
    saveEdited(s);
}

void handleDrag(ViewerState &s, int button, float dx, float dy, VkExtent2D frame) {
  if (button == 0)
    orbitCamera(s.scene.camera, dx, dy);
  else
    panCamera(s.scene.camera, dx, dy, float(frame.height));
}

void fly(ViewerState &s, double seconds, const std::function<bool(const char *)> &held) {
  glm::vec3 move(0.0f);
  if (held("w")) move.z += 1;
  if (held("s")) move.z -= 1;
  if (held("d")) move.x += 1;
  if (held("a")) move.x -= 1;
  if (held("e")) move.y += 1;
  if (held("q")) move.y -= 1;
  if (move != glm::vec3(0.0f)) flyCamera(s.scene.camera, move * float(seconds) * kFlySpeed);
}

} // namespace sl
