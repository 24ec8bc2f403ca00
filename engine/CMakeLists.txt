# One library target per layer (see ../shared DESIGN). Only vk and render include Vulkan.

texel_add_library(core
  SOURCES core/result.cpp core/assert.cpp core/log.cpp core/hash.cpp core/paths.cpp core/file_io.cpp
          core/stats.cpp core/memory_budget.cpp core/progress.cpp)
# Where an installed texel finds its shaders and plugin when a program is not beside them.
target_compile_definitions(texel_core PRIVATE TEXEL_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")

texel_add_library(math
  SOURCES math/camera.cpp math/quadratic.cpp math/two_part_mapping.cpp math/environment_math.cpp math/surface_detail.cpp math/ibl_math.cpp
  DEPS texel::core glm::glm Threads::Threads)

texel_add_library(image
  SOURCES image/image.cpp image/image_io.cpp image/codecs.cpp image/oiio_loader.cpp image/image_diff.cpp image/plot_layout.cpp image/pyramid.cpp image/texture_load.cpp image/texture_cache.cpp image/ripmap.cpp image/environment_image.cpp image/height_to_normal.cpp image/environment_integrals.cpp image/ktx2.cpp image/ktx2_descriptor.cpp image/block_decode.cpp image/uastc.cpp image/etc1s.cpp image/etc1s_slice.cpp image/bc7.cpp image/bc7_encode.cpp image/bc6h.cpp image/bc6h_encode.cpp image/ktx2_write.cpp
  DEPS texel::core texel::math glm::glm
  PRIVATE_DEPS Imath::Imath PNG::PNG JPEG::JPEG zstd::libzstd_shared ${CMAKE_DL_LIBS})
# Image uses Imath's half in its .cpp only.

# OpenImageIO, loaded by texel_image on first use (image/oiio_api.hpp): every format but
# PNG and JPEG, EXR output, and text in plots and contact sheets. Beside the programs,
# in lib/texel, in the build tree as in an install.
add_library(texel_oiio MODULE image/oiio_plugin.cpp image/plot.cpp image/contact_sheet.cpp)
target_link_libraries(texel_oiio PRIVATE texel::image texel::warnings OpenImageIO::OpenImageIO)
set_target_properties(texel_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/texel
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS texel_oiio LIBRARY DESTINATION lib/texel)

texel_add_library(scene
  SOURCES scene/scene.cpp scene/primitives.cpp scene/procedural.cpp scene/builtin_scenes.cpp
          scene/uv_generation.cpp scene/uv_distortion.cpp scene/filter_presets.cpp
          scene/gltf_loader.cpp scene/gltf_validate.cpp scene/gltf_validate_buffers.cpp
          scene/gltf_validate_materials.cpp scene/gltf_validate_meshes.cpp scene/gltf_validate_nodes.cpp
          scene/gltf_accessors.cpp scene/gltf_materials.cpp scene/gltf_extension_reader.cpp
          scene/material_modules.cpp scene/materials/ior.cpp scene/materials/specular.cpp
          scene/materials/clearcoat.cpp scene/materials/anisotropy.cpp scene/materials/iridescence.cpp
          scene/gltf_meshes.cpp scene/gltf_nodes.cpp scene/gltf_compression.cpp scene/tinygltf_impl.cpp scene/tangents.cpp
          scene/ray_trace.cpp scene/bvh.cpp scene/normal_bake.cpp scene/displacement.cpp scene/highlight_cube.cpp
  DEPS texel::core texel::math texel::image glm::glm Threads::Threads
  PRIVATE_DEPS draco::draco meshoptimizer::meshoptimizer)
# tinygltf is compiled header-only in scene/tinygltf_impl.cpp without stb_image (images go
# through image::decode_image); Debian's libtinygltf.so is not linked. Its headers come from
# find_package(TinyGLTF) and nlohmann-json.
get_target_property(_tinygltf_includes TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
if(_tinygltf_includes)
  target_include_directories(texel_scene SYSTEM PRIVATE ${_tinygltf_includes})
endif()
target_compile_definitions(texel_scene PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)

# The shaders' texture-slot declarations from scene::kSlots (shaders/CMakeLists.txt runs it).
add_executable(texel-slot-glsl scene/slot_glsl_gen.cpp)
target_link_libraries(texel-slot-glsl PRIVATE texel::scene texel::warnings)
set_target_properties(texel-slot-glsl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)

texel_add_library(shader
  SOURCES shader/include_resolver.cpp shader/shader_compiler.cpp
  DEPS texel::core
  PRIVATE_DEPS glslang::SPIRV glslang::glslang glslang::glslang-default-resource-limits)
# Debian's glslang is built without RTTI: UBSan's vptr check would need its typeinfo.
if(TEXEL_SANITIZE)
  target_compile_options(texel_shader PRIVATE -fno-sanitize=vptr)
endif()

texel_add_library(vk
  SOURCES vk/check.cpp vk/context.cpp vk/memory.cpp vk/buffer.cpp vk/image.cpp vk/commands.cpp
          vk/texture.cpp vk/sampler.cpp vk/gpu_timer.cpp vk/pipeline_cache.cpp
          vk/descriptors.cpp vk/pass.cpp vk/uploads.cpp
  DEPS texel::core texel::image Vulkan::Vulkan)

texel_add_library(render
  SOURCES render/tonemap.cpp render/render_target.cpp render/pipeline.cpp render/material_features.cpp
          render/render_stats.cpp render/gpu_scene.cpp render/sampler_keys.cpp render/texture_levels.cpp render/renderer.cpp render/renderer_pipelines.cpp render/texture_probe.cpp render/gpu_lab.cpp
          render/view.cpp render/pipeline_library.cpp render/compute_mips.cpp
          render/environment_maps.cpp render/environment_module.cpp render/frame.cpp
          render/renderer_draws.cpp render/ibl.cpp render/ibl_maps.cpp render/ibl_module.cpp render/lights_module.cpp render/techniques.cpp render/displacement_module.cpp
  DEPS texel::vk texel::shader texel::scene texel::math glm::glm)
# The split-sum BRDF table, computed when texel is built (render/brdf_table_gen.cpp).
add_executable(texel-brdf-table render/brdf_table_gen.cpp)
target_link_libraries(texel-brdf-table PRIVATE texel::math texel::warnings)
set_target_properties(texel-brdf-table PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
set(_brdf_inc ${PROJECT_BINARY_DIR}/generated/render/brdf_table.inc)
add_custom_command(OUTPUT ${_brdf_inc}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated/render
  COMMAND texel-brdf-table 64 1024 ${_brdf_inc}
  DEPENDS texel-brdf-table
  COMMENT "Computing the BRDF table")
target_sources(texel_render PRIVATE ${_brdf_inc})
target_include_directories(texel_render PRIVATE ${PROJECT_BINARY_DIR}/generated)

texel_add_library(session
  SOURCES session/device.cpp session/session.cpp session/scene_policy.cpp
  DEPS texel::render texel::scene texel::image texel::core)

# The reports and the stability suite (report/registry.hpp: one table of modules).
texel_add_library(report
  SOURCES report/compressed.cpp report/environment.cpp report/filtering.cpp report/highlights.cpp report/ibl.cpp report/magnification.cpp report/materials.cpp report/normal_bake.cpp report/output.cpp report/projector.cpp report/registry.cpp report/stability.cpp report/stability_environment.cpp report/stability_extremes.cpp report/stability_highlights.cpp report/stability_ibl.cpp report/stability_math.cpp report/stability_render.cpp report/stability_shading.cpp report/stability_materials.cpp report/stability_surface.cpp report/surface.cpp report/temporal.cpp report/scale.cpp report/tess_surface.cpp report/uv_distortion.cpp
  DEPS texel::session texel::render texel::scene texel::image texel::math texel::core
  PRIVATE_DEPS Imath::Imath)

# Every header compiled alone in its layer (cmake/TexelHelpers.cmake): self-contained,
# and an include of a layer it may not use fails to compile.
foreach(_layer core math image scene shader vk render session report)
  texel_check_headers(${_layer})
endforeach()

# The CMake package: find_package(texel) gives texel::core ... texel::render, texel::session, texel::report.
include(CMakePackageConfigHelpers)
install(EXPORT texelTargets NAMESPACE texel:: DESTINATION lib/cmake/texel)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/texelConfig.cmake.in
  ${PROJECT_BINARY_DIR}/texelConfig.cmake INSTALL_DESTINATION lib/cmake/texel)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/texelConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/texelConfig.cmake ${PROJECT_BINARY_DIR}/texelConfigVersion.cmake
        DESTINATION lib/cmake/texel)
