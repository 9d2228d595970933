# The engine is split by concept so that CPU-only tests link no Vulkan code.
add_library(shadelab_scene STATIC
  core/atomic_file.cpp
  core/log.cpp
  scene/scene.cpp
  scene/scene_loader.cpp
  scene/scene_writer.cpp
  scene/mesh.cpp
  scene/primitives.cpp
  scene/transform.cpp
  scene/object_mesh.cpp
  scene/mapping.cpp
  scene/gltf_import.cpp
  scene/gltf_scene.cpp
  shading/pack.cpp
  shading/shadow_views.cpp
  texture/texture_image.cpp
  texture/cube_faces.cpp
  texture/procedural.cpp
  texture/texture_sampler.cpp)
target_include_directories(shadelab_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/shaders/include)
# Scene loading decodes texture images (OpenImageIO) and imports glTF files (tinygltf, whose
# own image decoder is replaced by ours so that every image goes through one path).
find_package(TinyGLTF REQUIRED)
target_link_libraries(shadelab_scene PUBLIC glm::glm fmt::fmt
                                     PRIVATE nlohmann_json::nlohmann_json PkgConfig::OIIO TinyGLTF::TinyGLTF)

add_library(shadelab_reference STATIC
  reference/raster_reference.cpp
  reference/exact_reference.cpp)
target_link_libraries(shadelab_reference PUBLIC shadelab_scene Threads::Threads)

# 8-bit PNGs go through our own encoder on libdeflate (image/png_encoder.h says why); every
# other format through OpenImageIO.
add_library(shadelab_image STATIC
  image/image_io.cpp
  image/metrics.cpp
  image/png_encoder.cpp)
target_link_libraries(shadelab_image PUBLIC shadelab_scene PRIVATE PkgConfig::OIIO PkgConfig::DEFLATE)
# The row filters vectorise at -O3: GCC 12's -O2 ("very cheap") cost model rejects their loops.
set_source_files_properties(image/png_encoder.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")

add_library(shadelab_gpu STATIC
  gpu/buffer.cpp
  gpu/commands.cpp
  gpu/context.cpp
  gpu/descriptors.cpp
  gpu/image.cpp
  gpu/offscreen_target.cpp
  gpu/pipeline.cpp
  gpu/pipeline_cache.cpp
  gpu/samplers.cpp
  gpu/shaders.cpp
  gpu/texture.cpp
  gpu/timestamps.cpp
  gpu/vk_check.cpp)
target_link_libraries(shadelab_gpu PUBLIC shadelab_scene shadelab_image Vulkan::Vulkan)

add_library(shadelab_render STATIC
  render/features.cpp
  render/gpu_scene.cpp
  render/render_frame.cpp
  render/renderer.cpp)
target_link_libraries(shadelab_render PUBLIC shadelab_gpu shadelab_image)
add_dependencies(shadelab_render shadelab_shaders)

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

# Offscreen batch renders (docs/batch.md): job files, work items and shards, the run loop with
# its encoder pool; used by `shadelab batch` and tests/test_batch.cpp.
add_library(shadelab_batch STATIC
  batch/job_file.cpp
  batch/job_messages.cpp
  batch/job_scene.cpp
  batch/worker_pool.cpp
  batch/batch_progress.cpp
  batch/batch_runner.cpp)
target_link_libraries(shadelab_batch PUBLIC shadelab_render Threads::Threads
                                     PRIVATE nlohmann_json::nlohmann_json PkgConfig::OIIO)

# GLSL -> SPIR-V at run time (the viewer's shader hot reload) with the glslang library, by the
# build's rules (gpu/shader_compiler.h); SPIRV-Tools validates the result like spirv-val. Its own
# library so that only the viewer links glslang. Debian's glslang config names the SPIRV-Tools
# libraries without targets, so they are linked by name from the system folder.
find_package(glslang CONFIG REQUIRED)
add_library(shadelab_shader_compiler STATIC gpu/shader_compiler.cpp)
# Debian's glslang is built without RTTI: UBSan's vptr check needs typeinfo it does not have.
target_compile_options(shadelab_shader_compiler PRIVATE -fno-sanitize=vptr)
target_include_directories(shadelab_shader_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_shader_compiler PUBLIC fmt::fmt
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits SPIRV-Tools)

# The interactive viewer (`shadelab view`, docs/viewer.md): GLFW window and swapchain, camera
# controls, scripted input, and the Dear ImGui panel. Debian's libimgui-dev ships the core as a
# static library and the platform backends as sources, which are compiled in here.
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(SHADELAB_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(shadelab_view STATIC
  view/camera_control.cpp
  view/input_script.cpp
  view/window.cpp
  view/swapchain.cpp
  view/ui.cpp
  view/viewer.cpp
  view/shader_reload.cpp
  ${SHADELAB_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${SHADELAB_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
find_path(SHADELAB_IMGUI_BACKEND_HEADERS imgui_impl_vulkan.h PATH_SUFFIXES imgui/backends REQUIRED)
target_include_directories(shadelab_view PRIVATE ${SHADELAB_IMGUI_BACKEND_HEADERS})
target_link_libraries(shadelab_view PUBLIC shadelab_render shadelab_shader_compiler PkgConfig::GLFW3
                                    PRIVATE PkgConfig::IMGUI)
# Third-party backend sources: not ours to warn about.
set_source_files_properties(${SHADELAB_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${SHADELAB_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp PROPERTIES COMPILE_OPTIONS "-w")
