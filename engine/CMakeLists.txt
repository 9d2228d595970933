# The engine is split by concept so that CPU-only tests link no Vulkan code.
add_library(shadelab_scene STATIC
  core/log.cpp
  scene/scene.cpp
  scene/scene_loader.cpp
  scene/mesh.cpp
  scene/primitives.cpp
  scene/transform.cpp
  shading/pack.cpp)
target_include_directories(shadelab_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/shaders/include)
target_link_libraries(shadelab_scene PUBLIC glm::glm fmt::fmt PRIVATE nlohmann_json::nlohmann_json)

add_library(shadelab_reference STATIC
  reference/raster_reference.cpp
  reference/exact_reference.cpp)
target_link_libraries(shadelab_reference PUBLIC shadelab_scene Threads::Threads)

add_library(shadelab_image STATIC
  image/image_io.cpp
  image/metrics.cpp)
target_link_libraries(shadelab_image PUBLIC shadelab_scene PRIVATE PkgConfig::OIIO)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/context.cpp)
  file(GLOB SHADELAB_GPU_SOURCES CONFIGURE_DEPENDS gpu/*.cpp)
  add_library(shadelab_gpu STATIC ${SHADELAB_GPU_SOURCES})
  target_link_libraries(shadelab_gpu PUBLIC shadelab_scene shadelab_image Vulkan::Vulkan)

  file(GLOB SHADELAB_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp)
  add_library(shadelab_render STATIC ${SHADELAB_RENDER_SOURCES})
  target_link_libraries(shadelab_render PUBLIC shadelab_gpu shadelab_image)
  add_dependencies(shadelab_render shadelab_shaders)
endif()

add_library(shadelab_bench STATIC bench/bench.cpp)
target_link_libraries(shadelab_bench PUBLIC shadelab_render shadelab_reference PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(shadelab_bench PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  SHADELAB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The plotting script travels beside the executables (found like the shaders).
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_bench.py ${CMAKE_BINARY_DIR}/bin/plot_bench.py COPYONLY)

# The numerical hard-case checker (docs/robustness.md): renders, scans and compares with the CPU
# reference; used by `shadelab check` and tests/test_hard_cases.cpp.
add_library(shadelab_check STATIC check/checker.cpp)
target_link_libraries(shadelab_check PUBLIC shadelab_render shadelab_reference)
