# shadelab_compile_shaders(TARGET name SOURCES a.vert b.frag ... INCLUDE_DIRS dir ...
#                          [CONTROLS_DEFINE MACRO])
# Compiles each GLSL file to SPIR-V in SHADELAB_SHADER_OUTPUT_DIR with glslangValidator, using its
# --depfile so that editing an #included header rebuilds exactly the shaders that include it, and
# validates every result with spirv-val. With CONTROLS_DEFINE, each file is compiled a second time
# with -DMACRO into NAME.controls.spv: the negative-control variant (test-only; docs/robustness.md),
# which the renderer loads only for pipelines with naive bits. The custom target `name` depends on
# all outputs and lists them in its property SHADELAB_SPIRV_FILES (cmake/Install.cmake installs
# them).
function(shadelab_compile_one_shader src spv dep include_flags)
  get_filename_component(name ${spv} NAME)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SHADELAB_SHADER_OUTPUT_DIR}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 ${include_flags} ${ARGN}
            --depfile ${dep} -o ${spv} ${src}
    COMMAND ${SPIRV_VAL} --target-env vulkan1.3 ${spv}
    DEPENDS ${src}
    DEPFILE ${dep}
    COMMENT "GLSL -> SPIR-V ${name}"
    VERBATIM)
endfunction()

function(shadelab_compile_shaders)
  cmake_parse_arguments(ARG "" "TARGET;CONTROLS_DEFINE" "SOURCES;INCLUDE_DIRS" ${ARGN})
  set(include_flags)
  foreach(dir ${ARG_INCLUDE_DIRS})
    list(APPEND include_flags "-I${dir}")
  endforeach()
  set(outputs)
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME)
    get_filename_component(abs ${src} ABSOLUTE)
    set(spv ${SHADELAB_SHADER_OUTPUT_DIR}/${name}.spv)
    shadelab_compile_one_shader(${abs} ${spv} ${CMAKE_CURRENT_BINARY_DIR}/${name}.d
                                "${include_flags}")
    list(APPEND outputs ${spv})
    if(ARG_CONTROLS_DEFINE)
      set(spv ${SHADELAB_SHADER_OUTPUT_DIR}/${name}.controls.spv)
      shadelab_compile_one_shader(${abs} ${spv} ${CMAKE_CURRENT_BINARY_DIR}/${name}.controls.d
                                  "${include_flags}" -D${ARG_CONTROLS_DEFINE})
      list(APPEND outputs ${spv})
    endif()
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${outputs})
  set_property(TARGET ${ARG_TARGET} PROPERTY SHADELAB_SPIRV_FILES ${outputs})
endfunction()
