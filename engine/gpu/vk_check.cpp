#include "gpu/vk_check.h"

#include <cstdio>
#include <cstdlib>

namespace sl {

const char *vkResultName(VkResult result) {
  switch (result) {
#define SL_CASE(x)                                                                                 \
  case x:                                                                                          \
    return #x;
    SL_CASE(VK_SUCCESS)
    SL_CASE(VK_NOT_READY)
    SL_CASE(VK_TIMEOUT)
    SL_CASE(VK_EVENT_SET)
    SL_CASE(VK_EVENT_RESET)
    SL_CASE(VK_INCOMPLETE)
    SL_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    SL_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    SL_CASE(VK_ERROR_INITIALIZATION_FAILED)
    SL_CASE(VK_ERROR_DEVICE_LOST)
    SL_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    SL_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    SL_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    SL_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    SL_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    SL_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    SL_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    SL_CASE(VK_ERROR_FRAGMENTED_POOL)
    SL_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    SL_CASE(VK_ERROR_SURFACE_LOST_KHR)
    SL_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    SL_CASE(VK_SUBOPTIMAL_KHR)
    SL_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef SL_CASE
  default:
    return "VK_ERROR_(unknown)";
  }
}

void vkCheckFailed(VkResult result, const char *call, const char *file, int line) {
  std::fprintf(stderr, "%s:%d: %s failed: %s\n", file, line, call, vkResultName(result));
  std::abort();
}

} // namespace sl
