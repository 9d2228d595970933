add_executable(shadelab
  shadelab/main.cpp
  shadelab/cmd_render.cpp
  shadelab/cmd_info.cpp)
target_link_libraries(shadelab PRIVATE shadelab_render CLI11::CLI11)
target_include_directories(shadelab PRIVATE ${PROJECT_SOURCE_DIR})
