shadelab_compile_shaders(TARGET shadelab_shaders
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    position.vert
    flat.vert
    flat_faces.comp
    flat.frag
    constant.frag
    gouraud.vert
    gouraud.frag
    phong.vert
    phong.frag
    sky.vert
    sky.frag
    shadow.vert
    shadow.frag)
