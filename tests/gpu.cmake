# GPU tests: they render on the default Vulkan device (lavapipe in CI) with validation on.
shadelab_test(test_gpu_render LIBS shadelab_render shadelab_reference
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gpu_render.cpp)
add_dependencies(test_gpu_render shadelab_shaders)

shadelab_test(test_layout LIBS shadelab_scene SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_layout.cpp)
target_compile_definitions(test_layout PRIVATE SHADELAB_GLSLANG="${GLSLANG_VALIDATOR}")

shadelab_test(test_cli LIBS shadelab_image SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_cli.cpp)
target_compile_definitions(test_cli PRIVATE SHADELAB_EXE="$<TARGET_FILE:shadelab>")
add_dependencies(test_cli shadelab)
