# shadelab_compile_shaders(TARGET name SOURCES a.vert b.frag ... INCLUDE_DIRS dir ...)
# Compiles each GLSL file to SPIR-V in SHADELAB_SHADER_OUTPUT_DIR with glslangValidator, using its
# --depfile so that editing an #included header rebuilds exactly the shaders that include it, and
# validates every result with spirv-val. The custom target `name` depends on all outputs.
function(shadelab_compile_shaders)
  cmake_parse_arguments(ARG "" "TARGET" "SOURCES;INCLUDE_DIRS" ${ARGN})
  set(include_flags)
  foreach(dir ${ARG_INCLUDE_DIRS})
    list(APPEND include_flags "-I${dir}")
  endforeach()
  set(outputs)
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME)
    get_filename_component(abs ${src} ABSOLUTE)
    set(spv ${SHADELAB_SHADER_OUTPUT_DIR}/${name}.spv)
    set(dep ${CMAKE_CURRENT_BINARY_DIR}/${name}.d)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${SHADELAB_SHADER_OUTPUT_DIR}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 ${include_flags}
              --depfile ${dep} -o ${spv} ${abs}
      COMMAND ${SPIRV_VAL} --target-env vulkan1.3 ${spv}
      DEPENDS ${abs}
      DEPFILE ${dep}
      COMMENT "GLSL -> SPIR-V ${name}"
      VERBATIM)
    list(APPEND outputs ${spv})
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${outputs})
endfunction()
