#pragma once
// A GLFW window with a Vulkan surface. GLFW is initialised by the first createWindow and
// terminated by the last destroyWindow of the process (the viewer has one window).
// Order: windowInstanceExtensions() -> createContext(with them, swapchain = true) ->
// createWindow -> createSurface (which checks that the context's queue can present to it).
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/result.h"
#include "gpu/context.h"

namespace sl {

struct Window {
  GLFWwindow *window = nullptr;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
};

// Initialises GLFW (once) and returns the instance extensions a surface needs; fails when there
// is no display or GLFW has no Vulkan loader.
Result<std::vector<const char *>> windowInstanceExtensions();

// A resizable window of `width` × `height` screen coordinates, no client API (Vulkan).
Result<Window> createWindow(const std::string &title, std::uint32_t width, std::uint32_t height);
Result<void> createSurface(const GpuContext &context, Window &window);
void destroyWindow(const GpuContext &context, Window &window); // surface, window, then GLFW

// The framebuffer size in pixels ({0, 0} while minimised).
VkExtent2D framebufferExtent(const Window &window);

} // namespace sl
