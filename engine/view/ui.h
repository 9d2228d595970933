#pragma once
// The Dear ImGui panel (imgui 1.86, GLFW + Vulkan backends compiled into shadelab_view).
// The overlay is drawn into the swapchain image inside the swapchain's overlay render pass, after
// the offscreen frame was blitted in; it is never part of a screenshot.
// Editing a light or material value changes uniform or push-constant data only (a material's α,
// once edited, is raised with pow at run time: one more variant, then none per value); switching a
// light on or off changes the light counts and therefore selects another pipeline variant; a
// texture's wrap or filter rebuilds its sampler (PanelState::texturesEdited).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/context.h"
#include "scene/scene.h"
#include "view/swapchain.h"
#include "view/window.h"

namespace sl {

inline constexpr std::size_t kFrameHistory = 120;

// What the panel shows and edits.
struct PanelState {
  Scene *scene = nullptr;                          // lights, materials edited in place
  std::vector<char> *lightOn = nullptr;            // one per scene light
  std::optional<ShadingMethod> *shading = nullptr; // nullopt: each object's own method
  std::vector<char> *shininessEdited = nullptr;    // one per material: its α was dragged
  std::array<float, kFrameHistory> gpuHistoryMs{}; // ring buffer
  std::size_t historyNext = 0;
  double gpuMs = 0, cpuMs = 0; // last frame: scene render (timestamps) and whole loop iteration
  std::uint64_t triangles = 0;
  VkExtent2D extent{};
  std::string device;
  std::string status; // last message (screenshot written, error)
  // Shader hot reload: "shaders: watching DIR", the last reload, or its compile errors (red).
  std::string shaderStatus;
  bool shaderError = false;
  // Set when a texture's wrap or filter was edited: samplers (and, for trilinear, the mip chain)
  // change, so the viewer rebuilds the scene's textures; still no pipeline changes.
  bool texturesEdited = false;
  // What the scene uses and the passes a frame records (describeFeatures), for the "effects and
  // passes" section; derived each frame from the scene as drawn (lights switched off left out).
  std::string features;
};

struct Overlay {
  VkDescriptorPool pool = VK_NULL_HANDLE;
  bool initialised = false;
};

// Installs ImGui's GLFW callbacks, chaining to the ones the window already has.
Overlay createOverlay(const GpuContext &c, const Window &window, const Swapchain &swapchain);
void onSwapchainRecreated(const Swapchain &swapchain);
// ImGui frame: new frame, the panel (when visible), render. Returns whether ImGui wants the
// mouse or keyboard (the viewer then leaves those events to the panel).
void buildPanel(PanelState &state, bool visible);
bool panelWantsMouse();
bool panelWantsKeyboard();
void recordOverlay(VkCommandBuffer cmd); // inside the overlay render pass
void destroyOverlay(const GpuContext &c, Overlay &overlay);

} // namespace sl
