#include "view/window.h"

#include <fmt/format.h>

namespace sl {

namespace {

std::string lastGlfwError() {
  const char *description = nullptr;
  const int code = glfwGetError(&description);
  return code == GLFW_NO_ERROR ? "unknown error"
                               : fmt::format("{} (GLFW error {:#x})", description, code);
}

bool gGlfwInitialised = false; // process-wide by GLFW's own design

} // namespace

Result<std::vector<const char *>> windowInstanceExtensions() {
  if (!gGlfwInitialised) {
    if (!glfwInit())
      return Error{fmt::format("cannot open a window: {} (is DISPLAY set? under CI use Xvfb)",
                               lastGlfwError())};
    gGlfwInitialised = true;
  }
  if (!glfwVulkanSupported()) return Error{"GLFW found no Vulkan loader"};
  std::uint32_t count = 0;
  const char **names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) return Error{fmt::format("no Vulkan surface support: {}", lastGlfwError())};
  return std::vector<const char *>(names, names + count);
}

Result<Window> createWindow(const std::string &title, std::uint32_t width, std::uint32_t height) {
  if (Result<std::vector<const char *>> ok = windowInstanceExtensions(); !ok) return ok.error();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  Window w;
  w.window = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
  if (!w.window) return Error{fmt::format("cannot create a window: {}", lastGlfwError())};
  return w;
}

Result<void> createSurface(const GpuContext &c, Window &w) {
  if (VkResult r = glfwCreateWindowSurface(c.instance, w.window, nullptr, &w.surface);
      r != VK_SUCCESS)
    return Error{fmt::format("cannot create a Vulkan surface: {}", lastGlfwError())};
  VkBool32 present = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(c.physicalDevice, c.queueFamily, w.surface, &present);
  if (!present)
    return Error{fmt::format("device '{}' cannot present to this window from queue family {}",
                             c.chosen.name, c.queueFamily)};
  return {};
}

void destroyWindow(const GpuContext &c, Window &w) {
  if (w.surface) vkDestroySurfaceKHR(c.instance, w.surface, nullptr);
  if (w.window) glfwDestroyWindow(w.window);
  w = {};
  if (gGlfwInitialised) glfwTerminate();
  gGlfwInitialised = false;
}

VkExtent2D framebufferExtent(const Window &w) {
  int width = 0, height = 0;
  glfwGetFramebufferSize(w.window, &width, &height);
  return {std::uint32_t(std::max(width, 0)), std::uint32_t(std::max(height, 0))};
}

} // namespace sl
