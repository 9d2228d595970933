add_executable(shadelab
  shadelab/main.cpp
  shadelab/cmd_render.cpp
  shadelab/cmd_info.cpp
  shadelab/cmd_reference.cpp
  shadelab/cmd_compare.cpp
  shadelab/cmd_check.cpp
  shadelab/cmd_bench.cpp)
target_link_libraries(shadelab PRIVATE shadelab_render shadelab_reference CLI11::CLI11)
target_include_directories(shadelab PRIVATE ${PROJECT_SOURCE_DIR})
