# GLSL is compiled at run time; the sources are copied next to the programs
# (build/share/texel/shaders, the same relative place as an install) so that texel finds
# them from any working directory. Never commit or install .spv files.
set(TEXEL_SHADER_SOURCES
  include/frame.glsl include/material.glsl include/math.glsl include/tonemap.glsl include/bicubic.glsl
  include/ripmap.glsl include/texture_filter.glsl include/footprint.glsl include/pbr.glsl include/lights.glsl include/projectors.glsl
  include/materials/ior.glsl include/materials/specular.glsl include/materials/clearcoat.glsl
  include/materials/anisotropy.glsl include/materials/iridescence.glsl
  include/environment.glsl include/surface.glsl env/skybox.vert env/skybox.frag compute/environment.comp compute/prefilter.comp include/ibl.glsl
  basic/lit.vert basic/lit.frag
  post/fullscreen.vert post/tonemap.frag
  tools/probe.comp
  compute/downsample.comp
  tess/flat_patch.vert tess/flat_patch.tesc tess/flat_patch.tese tess/flat_patch.frag
  tess/displace.vert tess/displace.tesc tess/displace.tese)

set(_outputs)
foreach(src IN LISTS TEXEL_SHADER_SOURCES)
  set(out ${PROJECT_BINARY_DIR}/share/texel/shaders/${src})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    COMMENT "shader ${src}" VERBATIM)
  list(APPEND _outputs ${out})
endforeach()
# Generated from scene::kSlots (engine/scene/slot_glsl_gen.cpp).
set(_slots ${PROJECT_BINARY_DIR}/share/texel/shaders/include/material_slots.glsl)
add_custom_command(OUTPUT ${_slots}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/texel/shaders/include
  COMMAND texel-slot-glsl ${_slots}
  DEPENDS texel-slot-glsl
  COMMENT "shader include/material_slots.glsl (from scene::kSlots)" VERBATIM)
list(APPEND _outputs ${_slots})
add_custom_target(texel_shaders ALL DEPENDS ${_outputs})
install(FILES ${_slots} DESTINATION share/texel/shaders/include)

foreach(src IN LISTS TEXEL_SHADER_SOURCES)
  get_filename_component(dir ${src} DIRECTORY)
  install(FILES ${src} DESTINATION share/texel/shaders/${dir})
endforeach()
