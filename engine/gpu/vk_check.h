#pragma once
// VK_CHECK: for calls that fail only through a programming error or a lost device. It never
// compiles out: it prints the file, line, call and result name, then aborts. Expected failures
// (no device, an unsupported format) are reported as sl::Error by the functions that can meet them.
#include <vulkan/vulkan.h>

namespace sl {
// Debian 12's Vulkan headers have no vk_enum_string_helper.h, hence this small table.
const char *vkResultName(VkResult result);
[[noreturn]] void vkCheckFailed(VkResult result, const char *call, const char *file, int line);
} // namespace sl

#define VK_CHECK(call)                                                                             \
  do {                                                                                             \
    VkResult vkCheckResult_ = (call);                                                              \
    if (vkCheckResult_ != VK_SUCCESS)                                                              \
      ::sl::vkCheckFailed(vkCheckResult_, #call, __FILE__, __LINE__);                              \
  } while (0)
