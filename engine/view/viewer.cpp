#include "view/viewer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "core/log.h"
#include "gpu/commands.h"
#include "gpu/image.h"
#include "gpu/offscreen_target.h"
#include "gpu/vk_check.h"
#include "image/image_io.h"
#include "render/features.h"
#include "render/gpu_scene.h"
#include "render/render_frame.h"
#include "render/renderer.h"
#include "io/scene_writer.h"
#include "view/camera_control.h"
#include "view/shader_reload.h"
#include "view/swapchain.h"
#include "view/ui.h"
#include "view/window.h"

namespace sl {

namespace {

namespace fs = std::filesystem;

constexpr double kScriptFrameSeconds = 1.0 / 60.0; // fly steps are deterministic in scripts
constexpr float kFlySpeed = 1.0f;                  // distances to the target per second

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Everything the viewer owns; torn down in reverse order of creation after the device is idle.
struct Viewer {
  GpuContext context;
  Window window;
  Renderer renderer;
  GpuScene gpuScene;
  OffscreenTarget target;
  bool targetInTransferSrc = false; // the last renderFrame read it back (copy source layout)
  // Split view (key 4): flat | Gouraud | Phong side by side, each rendered into its own third of
  // the window, then blitted next to each other. Created on first use, resized with the window.
  bool split = false;
  std::array<OffscreenTarget, 3> splitTargets;
  std::array<bool, 3> splitInTransferSrc{};
  Swapchain swapchain;
  Overlay overlay;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence presentFence = VK_NULL_HANDLE; // the blit + overlay submission finished
  VkSemaphore acquired = VK_NULL_HANDLE;

  Scene scene; // edited by the panel and the camera controls
  Camera initialCamera;
  std::vector<char> lightOn;
  std::optional<ShadingMethod> shading;
  bool showUi = true, vsync = true, resized = false, scripted = false;
  std::set<std::string> heldKeys; // scripted `hold`
  double cursorX = 0, cursorY = 0;
  std::optional<BoundingSphere> bounds;
  PanelState panel;
  std::vector<fs::path> pendingScreenshots;
  std::uint32_t screenshotCounter = 0;
  std::vector<double> gpuTimes, cpuTimes;
  std::optional<Error> failure;           // a screenshot that could not be written, a script wait
  std::optional<ShaderWatch> shaderWatch; // hot reload on
  std::uint32_t reloadAttemptsSeen = 0;   // by the script's wait-reload
  // After a reload: Renderer::creations' size then, to add the first frame's pipeline creation
  // times to the panel's line.
  std::optional<std::size_t> creationsAtReload;
  std::chrono::steady_clock::time_point lastFrame = std::chrono::steady_clock::now();

  ~Viewer() {
    if (context.device) vkDeviceWaitIdle(context.device);
    destroyOverlay(context, overlay);
    if (acquired) vkDestroySemaphore(context.device, acquired, nullptr);
    if (presentFence) vkDestroyFence(context.device, presentFence, nullptr);
    if (pool) vkDestroyCommandPool(context.device, pool, nullptr);
    if (swapchain.swapchain) destroySwapchain(context, swapchain);
    if (shaderWatch) destroyShaderWatch(*shaderWatch);
    if (renderer.context) {
      destroyOffscreenTarget(context, target);
      for (OffscreenTarget &t : splitTargets) destroyOffscreenTarget(context, t);
      destroyGpuScene(renderer, gpuScene);
      destroyRenderer(renderer);
    }
    if (window.window) destroyWindow(context, window);
    destroyContext(context);
  }
};

// The scene as drawn this frame: lights switched off in the panel are left out.
// The scene as drawn: a light switched off keeps its place with zero colours, so the light counts
// (specialization constants) and the shadow maps stay as they are and nothing is recompiled;
// only what it adds changes. A shadowed light switched off still renders its (now unused) map.
Scene frameScene(const Viewer &v) {
  Scene s = v.scene;
  for (std::size_t i = 0; i < s.lights.size(); ++i)
    if (!v.lightOn[i])
      s.lights[i].ambient = s.lights[i].diffuse = s.lights[i].specular = glm::vec3(0.0f);
  return s;
}

// The scene as saved: lights switched off left out.
Scene savedScene(const Viewer &v) {
  Scene s = v.scene;
  s.lights.clear();
  for (std::size_t i = 0; i < v.scene.lights.size(); ++i)
    if (v.lightOn[i]) s.lights.push_back(v.scene.lights[i]);
  return s;
}

// Materials edited in the panel reach the draws' push constants; no pipeline changes.
void patchMaterials(Viewer &v) {
  for (DrawItem &d : v.gpuScene.draws)
    d.material = packMaterial(v.scene.materials[v.scene.objects[d.objectIndex].material]);
}

// Ctrl+S: the scene as drawn (lights switched off left out; the shading keys are a view, like
// --shading, and are not saved) to a new file beside the original (scene_writer.h). The path
// written, or the one-line error, goes to the panel and stderr whatever the log level.
void saveEdited(Viewer &v) {
  Result<fs::path> saved = saveEditedScene(savedScene(v));
  if (!saved) {
    v.panel.status = saved.error().message;
    log::write(log::Level::Error, "viewer: " + saved.error().message);
    if (v.scripted) v.failure = saved.error();
    return;
  }
  v.panel.status = "saved " + saved->string();
  log::write(log::Level::Info, "viewer: saved the scene to " + saved->string());
}

float aspect(const Viewer &v) {
  return float(v.target.extent.width) / float(std::max(v.target.extent.height, 1u));
}

void handleKey(Viewer &v, std::string_view key) {
  if (key == "1")
    v.shading = ShadingMethod::Flat;
  else if (key == "2")
    v.shading = ShadingMethod::Gouraud;
  else if (key == "3")
    v.shading = ShadingMethod::Phong;
  else if (key == "4")
    v.split = !v.split;
  else if (key == "r")
    v.scene.camera = v.initialCamera;
  else if (key == "f") {
    if (!v.bounds) v.bounds = sceneBounds(v.scene);
    frameCamera(v.scene.camera, *v.bounds, aspect(v));
  } else if (key == "p") {
    const std::string stem = v.scene.source.empty() ? "scene" : v.scene.source.stem().string();
    v.pendingScreenshots.push_back(fmt::format("{}-view-{}.png", stem, ++v.screenshotCounter));
  } else if (key == "h")
    v.showUi = !v.showUi;
  else if (key == "ctrl+s")
    saveEdited(v);
}

// button: 0 left (orbit), 1 right and 2 middle (pan).
void handleDrag(Viewer &v, int button, float dx, float dy) {
  if (button == 0)
    orbitCamera(v.scene.camera, dx, dy);
  else
    panCamera(v.scene.camera, dx, dy, float(v.target.extent.height));
}

void fly(Viewer &v, double seconds, auto held) {
  glm::vec3 move(0.0f);
  if (held("w")) move.z += 1;
  if (held("s")) move.z -= 1;
  if (held("d")) move.x += 1;
  if (held("a")) move.x -= 1;
  if (held("e")) move.y += 1;
  if (held("q")) move.y -= 1;
  if (move != glm::vec3(0.0f)) flyCamera(v.scene.camera, move * float(seconds) * kFlySpeed);
}

Viewer &viewerOf(GLFWwindow *w) { return *static_cast<Viewer *>(glfwGetWindowUserPointer(w)); }

void installCallbacks(Viewer &v) {
  glfwSetWindowUserPointer(v.window.window, &v);
  glfwSetFramebufferSizeCallback(v.window.window,
                                 [](GLFWwindow *w, int, int) { viewerOf(w).resized = true; });
  glfwSetKeyCallback(v.window.window, [](GLFWwindow *w, int key, int, int action, int mods) {
    Viewer &v = viewerOf(w);
    if (action != GLFW_PRESS || panelWantsKeyboard()) return;
    if (key == GLFW_KEY_ESCAPE)
      glfwSetWindowShouldClose(w, GLFW_TRUE);
    else if (key == GLFW_KEY_S && (mods & GLFW_MOD_CONTROL))
      handleKey(v, "ctrl+s");
    else if (key >= GLFW_KEY_1 && key <= GLFW_KEY_4)
      handleKey(v, std::string(1, char('1' + key - GLFW_KEY_1)));
    else if (key == GLFW_KEY_R || key == GLFW_KEY_F || key == GLFW_KEY_P || key == GLFW_KEY_H)
      handleKey(v, std::string(1, char('a' + key - GLFW_KEY_A)));
  });
  glfwSetCursorPosCallback(v.window.window, [](GLFWwindow *w, double x, double y) {
    Viewer &v = viewerOf(w);
    const float dx = float(x - v.cursorX), dy = float(y - v.cursorY);
    v.cursorX = x;
    v.cursorY = y;
    if (panelWantsMouse()) return;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
      handleDrag(v, 0, dx, dy);
    else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
      handleDrag(v, 1, dx, dy);
    else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
      handleDrag(v, 2, dx, dy);
  });
  glfwSetScrollCallback(v.window.window, [](GLFWwindow *w, double, double dy) {
    if (!panelWantsMouse()) zoomCamera(viewerOf(w).scene.camera, float(dy));
  });
}

void recreateSwapchain(Viewer &v, VkExtent2D extent) {
  vkDeviceWaitIdle(v.context.device);
  v.swapchain = createSwapchain(v.context, v.window.surface, extent, v.vsync, &v.swapchain);
  onSwapchainRecreated(v.swapchain);
  if (v.target.extent.width != v.swapchain.extent.width ||
      v.target.extent.height != v.swapchain.extent.height) {
    const std::uint32_t samples = std::uint32_t(v.target.samples);
    destroyOffscreenTarget(v.context, v.target);
    v.target = createOffscreenTarget(v.context, v.swapchain.extent, ColorFormat::Srgb8, samples);
  }
  v.resized = false;
}

// Shader hot reload: recompiles what changed in the watched folder (every kShaderPollInterval,
// or now when `force`) and reports it in the panel and on stderr. Between frames: a reload idles
// the device and the next renderFrame recreates the pipelines it draws with.
void pollShaders(Viewer &v, bool force) {
  if (!v.shaderWatch) return;
  const ReloadOutcome r = pollShaderWatch(*v.shaderWatch, v.renderer, force);
  if (r.kind == ReloadOutcome::Kind::Reloaded) {
    v.panel.shaderStatus = fmt::format("shaders: reloaded {} shader{} in {:.0f} ms", r.shaders,
                                       r.shaders == 1 ? "" : "s", r.milliseconds);
    v.panel.shaderError = false;
    v.creationsAtReload = v.renderer.creations.size();
    log::info("viewer: reloaded {} shader{} in {:.1f} ms (compile and swap)", r.shaders,
              r.shaders == 1 ? "" : "s", r.milliseconds);
  } else if (r.kind == ReloadOutcome::Kind::Failed) {
    v.panel.shaderStatus = "shaders: compile failed, the previous shaders stay:\n" + r.errors;
    v.panel.shaderError = true;
    log::warn("viewer: shader reload failed, the previous shaders stay:\n{}", r.errors);
  }
}

// The first frame after a reload recreated the pipelines it draws with: how long that took.
void reportPipelineRecreation(Viewer &v) {
  double ms = 0;
  const std::size_t first = *v.creationsAtReload;
  for (std::size_t i = first; i < v.renderer.creations.size(); ++i)
    ms += v.renderer.creations[i].milliseconds;
  const std::size_t n = v.renderer.creations.size() - first;
  v.panel.shaderStatus += fmt::format(", {} pipeline{} in {:.0f} ms", n, n == 1 ? "" : "s", ms);
  log::info("viewer: recreated {} pipeline{} in {:.1f} ms", n, n == 1 ? "" : "s", ms);
  v.creationsAtReload.reset();
}

// The script's wait-reload: until the watcher has tried a compile since the last wait (or the
// start), looking at the files every 50 ms without drawing.
Result<void> waitForReload(Viewer &v, const ScriptEvent &e) {
  auto failed = [&](const std::string &why) {
    return Error{fmt::format("--script line {}: wait-reload: {}", e.line, why)};
  };
  if (!v.shaderWatch) return failed("shader hot reload is off");
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(e.values[0]);
  while (v.shaderWatch->attempts == v.reloadAttemptsSeen) {
    if (std::chrono::steady_clock::now() > deadline)
      return failed(fmt::format("no shader change within {} s", e.values[0]));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    glfwPollEvents();
    pollShaders(v, true);
  }
  v.reloadAttemptsSeen = v.shaderWatch->attempts;
  return {};
}

// The split view's thirds: each a third of the window's width (the last pixels of a width that
// is not a multiple of 3 stay background), full height, in the viewer's sRGB format.
void ensureSplitTargets(Viewer &v) {
  const VkExtent2D extent{std::max(v.target.extent.width / 3, 1u), v.target.extent.height};
  for (OffscreenTarget &t : v.splitTargets) {
    if (t.color.image && t.extent.width == extent.width && t.extent.height == extent.height)
      continue;
    vkDeviceWaitIdle(v.context.device);
    destroyOffscreenTarget(v.context, t);
    t = createOffscreenTarget(v.context, extent, ColorFormat::Srgb8,
                              std::uint32_t(v.target.samples));
  }
}

// The split view as one image: the three methods' renders side by side, each as `render
// --shading M --size (W/3)xH` would draw it.
Result<void> writeSplitScreenshot(Viewer &v, const Scene &scene, const fs::path &path) {
  ensureSplitTargets(v);
  const VkExtent2D third = v.splitTargets[0].extent;
  const std::uint32_t width = 3 * third.width, height = third.height;
  if (isFloatImageFormat(path)) {
    ImageF image = makeImage(width, height, glm::vec4(0.0f));
    OffscreenTarget t = createOffscreenTarget(v.context, third, ColorFormat::Float32,
                                              std::uint32_t(v.target.samples));
    for (std::uint32_t i = 0; i < 3; ++i) {
      renderFrame(v.renderer, v.gpuScene, scene, t,
                  {.shading = kAllShadingMethods[i], .shininessAtRunTime = true});
      const ImageF part = readbackImage(t);
      for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < third.width; ++x)
          image.at(i * third.width + x, y) = part.at(x, y);
    }
    destroyOffscreenTarget(v.context, t);
    return writeImage(path, image);
  }
  std::vector<std::uint8_t> bytes(std::size_t(width) * height * 4);
  for (std::uint32_t i = 0; i < 3; ++i) {
    renderFrame(v.renderer, v.gpuScene, scene, v.splitTargets[i],
                {.shading = kAllShadingMethods[i], .shininessAtRunTime = true});
    v.splitInTransferSrc[i] = true;
    const std::vector<std::uint8_t> part = readbackBytes(v.splitTargets[i]);
    for (std::uint32_t y = 0; y < height; ++y)
      std::copy_n(part.begin() + std::ptrdiff_t(y) * third.width * 4, third.width * 4,
                  bytes.begin() + (std::ptrdiff_t(y) * width + i * third.width) * 4);
  }
  return writeImage8(path, width, height, bytes);
}

// The offscreen image of the scene as it is now (8-bit formats: the viewer's own sRGB target;
// float formats: a float target of the same size, as `render` does).
Result<void> writeScreenshot(Viewer &v, const Scene &scene, const fs::path &path) {
  if (Result<void> ok = checkOutputPath(path); !ok) return ok;
  if (v.split) return writeSplitScreenshot(v, scene, path);
  const FrameOptions options{.shading = v.shading, .readback = true, .shininessAtRunTime = true};
  if (isFloatImageFormat(path)) {
    OffscreenTarget t = createOffscreenTarget(v.context, v.target.extent, ColorFormat::Float32,
                                              std::uint32_t(v.target.samples));
    renderFrame(v.renderer, v.gpuScene, scene, t, options);
    Result<void> written = writeImage(path, readbackImage(t));
    destroyOffscreenTarget(v.context, t);
    return written;
  }
  renderFrame(v.renderer, v.gpuScene, scene, v.target, options);
  v.targetInTransferSrc = true;
  return writeImage8(path, v.target.extent.width, v.target.extent.height, readbackBytes(v.target));
}

// Blit the offscreen frame into the swapchain image, then the overlay pass (-> PRESENT_SRC).
void recordPresent(Viewer &v, std::uint32_t imageIndex) {
  VK_CHECK(vkResetCommandBuffer(v.cmd, 0));
  const VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                       .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
  VK_CHECK(vkBeginCommandBuffer(v.cmd, &begin));
  if (!v.targetInTransferSrc && !v.split)
    transitionImage(v.cmd, v.target.color, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
  const Image swapImage{.image = v.swapchain.images[imageIndex],
                        .format = v.swapchain.format,
                        .extent = v.swapchain.extent};
  // Waits on the acquire semaphore at the transfer stage (see the submit).
  transitionImage(v.cmd, swapImage, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkExtent2D src = v.target.extent, dst = v.swapchain.extent;
  const VkImageBlit region{.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                           .srcOffsets = {{0, 0, 0}, {int(src.width), int(src.height), 1}},
                           .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                           .dstOffsets = {{0, 0, 0}, {int(dst.width), int(dst.height), 1}}};
  if (!v.split) {
    vkCmdBlitImage(v.cmd, v.target.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                   swapImage.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region,
                   VK_FILTER_NEAREST);
  } else { // the background where the thirds leave pixels (widths not a multiple of 3), then them
    const glm::vec3 bg = v.scene.output.background;
    const VkClearColorValue clear{{bg.r, bg.g, bg.b, 1.0f}};
    const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(v.cmd, swapImage.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &clear, 1,
                         &all);
    memoryBarrier(v.cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    for (std::uint32_t i = 0; i < 3; ++i) {
      const OffscreenTarget &t = v.splitTargets[i];
      if (!v.splitInTransferSrc[i])
        transitionImage(v.cmd, t.color, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                        VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      const int w = int(t.extent.width), h = int(t.extent.height);
      const VkImageBlit third{.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                              .srcOffsets = {{0, 0, 0}, {w, h, 1}},
                              .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                              .dstOffsets = {{int(i) * w, 0, 0}, {int(i + 1) * w, h, 1}}};
      vkCmdBlitImage(v.cmd, t.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, swapImage.image,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &third, VK_FILTER_NEAREST);
    }
  }
  const VkRenderPassBeginInfo pass{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO,
                                   .renderPass = v.swapchain.overlayPass,
                                   .framebuffer = v.swapchain.framebuffers[imageIndex],
                                   .renderArea = {{0, 0}, dst}};
  vkCmdBeginRenderPass(v.cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
  recordOverlay(v.cmd);
  vkCmdEndRenderPass(v.cmd);
  VK_CHECK(vkEndCommandBuffer(v.cmd));
}

// One iteration: events, controls, panel, render, present. Returns false once the window closes.
bool drawFrame(Viewer &v) {
  const auto t0 = std::chrono::steady_clock::now();
  glfwPollEvents();
  if (glfwWindowShouldClose(v.window.window)) return false;
  const VkExtent2D extent = framebufferExtent(v.window);
  if (extent.width == 0 || extent.height == 0) { // minimised: nothing to present
    if (!v.scripted) glfwWaitEvents();
    return true;
  }
  if (v.resized || extent.width != v.swapchain.extent.width ||
      extent.height != v.swapchain.extent.height)
    recreateSwapchain(v, extent);

  const double seconds =
      v.scripted ? kScriptFrameSeconds
                 : std::min(std::chrono::duration<double>(t0 - v.lastFrame).count(), 0.1);
  v.lastFrame = t0;
  if (v.scripted)
    fly(v, seconds, [&](const char *k) { return v.heldKeys.count(k) > 0; });
  else if (!panelWantsKeyboard()) {
    GLFWwindow *w = v.window.window;
    fly(v, seconds,
        [&](const char *k) { return glfwGetKey(w, GLFW_KEY_A + (k[0] - 'a')) == GLFW_PRESS; });
  }

  pollShaders(v, false);
  v.panel.extent = v.target.extent;
  buildPanel(v.panel, v.showUi);
  if (v.panel.texturesEdited) {
    // New samplers (and mip chains): re-upload the scene; the pipelines stay.
    destroyGpuScene(v.renderer, v.gpuScene); // waits for the device first
    v.gpuScene = uploadScene(v.renderer, v.scene);
    v.panel.texturesEdited = false;
  }
  patchMaterials(v);
  const Scene scene = frameScene(v);
  v.panel.features = describeFeatures(deriveFeatures(scene, v.shading));
  FrameTiming timing;
  if (!v.split) {
    timing = renderFrame(v.renderer, v.gpuScene, scene, v.target,
                         {.shading = v.shading, .readback = false, .shininessAtRunTime = true});
    v.targetInTransferSrc = false;
  } else {
    ensureSplitTargets(v);
    for (std::uint32_t i = 0; i < 3; ++i) {
      const FrameTiming t = renderFrame(
          v.renderer, v.gpuScene, scene, v.splitTargets[i],
          {.shading = kAllShadingMethods[i], .readback = false, .shininessAtRunTime = true});
      timing.gpuMs += t.gpuMs;
      v.splitInTransferSrc[i] = false;
    }
  }
  if (v.creationsAtReload) reportPipelineRecreation(v);
  for (const fs::path &path : v.pendingScreenshots) {
    if (Result<void> ok = writeScreenshot(v, scene, path); !ok) {
      v.panel.status = ok.error().message;
      if (v.scripted) v.failure = ok.error();
    } else {
      v.panel.status = "wrote " + path.string();
      log::info("viewer: wrote {}", path.string());
    }
  }
  v.pendingScreenshots.clear();

  VK_CHECK(vkWaitForFences(v.context.device, 1, &v.presentFence, VK_TRUE, UINT64_MAX));
  std::uint32_t imageIndex = 0;
  VkResult acquired = vkAcquireNextImageKHR(v.context.device, v.swapchain.swapchain, UINT64_MAX,
                                            v.acquired, VK_NULL_HANDLE, &imageIndex);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    v.resized = true;
    return true;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) VK_CHECK(acquired);
  VK_CHECK(vkResetFences(v.context.device, 1, &v.presentFence));
  recordPresent(v, imageIndex);
  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  const VkSubmitInfo submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO,
                            .waitSemaphoreCount = 1,
                            .pWaitSemaphores = &v.acquired,
                            .pWaitDstStageMask = &waitStage,
                            .commandBufferCount = 1,
                            .pCommandBuffers = &v.cmd,
                            .signalSemaphoreCount = 1,
                            .pSignalSemaphores = &v.swapchain.renderDone[imageIndex]};
  VK_CHECK(vkQueueSubmit(v.context.queue, 1, &submit, v.presentFence));
  const VkPresentInfoKHR present{.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR,
                                 .waitSemaphoreCount = 1,
                                 .pWaitSemaphores = &v.swapchain.renderDone[imageIndex],
                                 .swapchainCount = 1,
                                 .pSwapchains = &v.swapchain.swapchain,
                                 .pImageIndices = &imageIndex};
  const VkResult presented = vkQueuePresentKHR(v.context.queue, &present);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR ||
      acquired == VK_SUBOPTIMAL_KHR)
    v.resized = true;
  else
    VK_CHECK(presented);

  const double cpuMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  v.gpuTimes.push_back(timing.gpuMs);
  v.cpuTimes.push_back(cpuMs);
  v.panel.gpuMs = timing.gpuMs;
  v.panel.cpuMs = cpuMs;
  v.panel.gpuHistoryMs[v.panel.historyNext] = float(timing.gpuMs);
  v.panel.historyNext = (v.panel.historyNext + 1) % kFrameHistory;
  return true;
}

// Resizes the window and waits (up to 2 s) until the framebuffer has the new size.
void resizeWindow(Viewer &v, int width, int height) {
  glfwSetWindowSize(v.window.window, width, height);
  for (int i = 0; i < 400; ++i) {
    glfwPollEvents();
    const VkExtent2D e = framebufferExtent(v.window);
    if (int(e.width) == width && int(e.height) == height) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  log::warn("viewer: the window did not reach {}x{}", width, height);
}

bool replay(Viewer &v, const ScriptEvent &e) {
  auto frames = [&](std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i)
      if (!drawFrame(v)) return false;
    return true;
  };
  switch (e.op) {
  case ScriptOp::Frames:
    return frames(e.count);
  case ScriptOp::Key:
    handleKey(v, e.name);
    return frames(1);
  case ScriptOp::Hold: {
    v.heldKeys.insert(e.name);
    const bool ok = frames(e.count);
    v.heldKeys.erase(e.name);
    return ok;
  }
  case ScriptOp::Drag: {
    const int button = e.name == "left" ? 0 : e.name == "right" ? 1 : 2;
    const float dx = (e.values[2] - e.values[0]) / float(e.count);
    const float dy = (e.values[3] - e.values[1]) / float(e.count);
    for (std::uint32_t i = 0; i < e.count; ++i) {
      handleDrag(v, button, dx, dy);
      if (!frames(1)) return false;
    }
    return true;
  }
  case ScriptOp::Scroll:
    zoomCamera(v.scene.camera, e.values[0]);
    return frames(1);
  case ScriptOp::Resize:
    resizeWindow(v, int(e.values[0]), int(e.values[1]));
    return frames(1);
  case ScriptOp::Screenshot:
    v.pendingScreenshots.push_back(e.name);
    return frames(1);
  case ScriptOp::WaitReload:
    if (Result<void> ok = waitForReload(v, e); !ok) {
      v.failure = ok.error();
      return false;
    }
    return frames(1);
  }
  return true;
}

Result<void> createViewer(Viewer &v, const ViewerOptions &o) {
  Result<std::vector<const char *>> extensions = windowInstanceExtensions();
  if (!extensions) return extensions.error();
  Result<GpuContext> context = createContext({.validation = o.validation,
                                              .device = o.device,
                                              .application = "shadelab view",
                                              .instanceExtensions = *extensions,
                                              .swapchain = true});
  if (!context) return context.error();
  v.context = std::move(*context);
  if (Result<void> ok = checkSampleCount(v.context, o.scene.output.samples); !ok) return ok;
  const std::string title = fmt::format("shadelab view - {}", o.scene.source.filename().string());
  Result<Window> window = createWindow(title, o.scene.output.width, o.scene.output.height);
  if (!window) return window.error();
  v.window = *window;
  if (Result<void> ok = createSurface(v.context, v.window); !ok) return ok;
  Result<Renderer> renderer = createRenderer(v.context);
  if (!renderer) return renderer.error();
  v.renderer = std::move(*renderer);
  v.gpuScene = uploadScene(v.renderer, o.scene);

  v.swapchain = createSwapchain(v.context, v.window.surface, framebufferExtent(v.window), v.vsync);
  v.target = createOffscreenTarget(v.context, v.swapchain.extent, ColorFormat::Srgb8,
                                   o.scene.output.samples);
  const VkCommandPoolCreateInfo poolInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                         .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                         .queueFamilyIndex = v.context.queueFamily};
  VK_CHECK(vkCreateCommandPool(v.context.device, &poolInfo, nullptr, &v.pool));
  const VkCommandBufferAllocateInfo allocInfo{.sType =
                                                  VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                              .commandPool = v.pool,
                                              .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                              .commandBufferCount = 1};
  VK_CHECK(vkAllocateCommandBuffers(v.context.device, &allocInfo, &v.cmd));
  const VkFenceCreateInfo fenceInfo{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,
                                    .flags = VK_FENCE_CREATE_SIGNALED_BIT};
  VK_CHECK(vkCreateFence(v.context.device, &fenceInfo, nullptr, &v.presentFence));
  const VkSemaphoreCreateInfo semInfo{.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VK_CHECK(vkCreateSemaphore(v.context.device, &semInfo, nullptr, &v.acquired));
  installCallbacks(v); // before ImGui, which chains to them
  v.overlay = createOverlay(v.context, v.window, v.swapchain);
  glfwGetCursorPos(v.window.window, &v.cursorX, &v.cursorY);
  return {};
}

} // namespace

Result<ViewerSummary> runViewer(const ViewerOptions &o) {
  Viewer v;
  v.scene = o.scene;
  v.initialCamera = o.scene.camera;
  v.lightOn.assign(o.scene.lights.size(), 1);
  v.shading = o.shading;
  v.showUi = o.ui;
  v.vsync = o.vsync;
  v.scripted = o.frames > 0 || !o.script.empty();
  if (!o.screenshot.empty())
    if (Result<void> ok = checkOutputPath(o.screenshot); !ok) return ok.error();
  if (Result<void> ok = createViewer(v, o); !ok) return ok.error();
  v.panel.scene = &v.scene;
  v.panel.lightOn = &v.lightOn;
  v.panel.shading = &v.shading;
  v.panel.triangles = v.gpuScene.triangleCount;
  v.panel.device = v.context.chosen.name;
  v.panel.shaderStatus = o.shaderSourceNote;
  if (!o.shaderSource.empty()) {
    Result<ShaderWatch> watch = createShaderWatch(o.shaderSource, v.renderer);
    if (!watch) return watch.error();
    v.shaderWatch = std::move(*watch);
    v.panel.shaderStatus = "shaders: watching " + v.shaderWatch->sourceDir.string();
  }

  bool open = true;
  if (v.scripted) {
    for (const ScriptEvent &e : o.script)
      if (!(open = replay(v, e))) break;
    for (std::uint32_t i = 0; open && i < o.frames; ++i) open = drawFrame(v);
    if (open && !o.screenshot.empty()) {
      v.pendingScreenshots.push_back(o.screenshot);
      drawFrame(v);
    }
  } else {
    while (drawFrame(v)) {
    }
  }
  vkDeviceWaitIdle(v.context.device);
  if (v.failure) return *v.failure;
  ViewerSummary summary{.frames = std::uint32_t(v.gpuTimes.size()),
                        .medianGpuMs = median(v.gpuTimes),
                        .medianCpuMs = median(v.cpuTimes),
                        .validationMessages = v.context.validation->total()};
  return summary;
}

} // namespace sl
