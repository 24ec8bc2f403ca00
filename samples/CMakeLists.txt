# Shared by the programs: their common options and the contact sheet they write.
add_library(texel_sample_common STATIC common/sheet_output.cpp)
add_library(texel::sample_common ALIAS texel_sample_common)
target_include_directories(texel_sample_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texel_sample_common PUBLIC texel::session texel::render texel::image CLI11::CLI11 PRIVATE texel::warnings)

# The texel CLI. Argument parsing lives in a library so unit tests can check it without
# a GPU.
add_library(texel_cli STATIC texel/cli_options.cpp texel/cli_values.cpp texel/commands.cpp texel/jobs.cpp texel/job_plan.cpp texel/job_runner.cpp texel/job_list.cpp texel/environment_options.cpp texel/surface_options.cpp texel/tool_commands.cpp texel/encode_command.cpp texel/cube_command.cpp)
add_library(texel::cli ALIAS texel_cli)
target_include_directories(texel_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texel_cli PUBLIC texel::sample_common texel::report texel::render texel::image texel::scene CLI11::CLI11
                      PRIVATE texel::warnings)

add_executable(texel texel/main.cpp)
target_link_libraries(texel PRIVATE texel::cli texel::warnings)
add_dependencies(texel texel_shaders texel_oiio)

# One program per technique.
function(texel_add_sample name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE texel::sample_common texel::image texel::scene CLI11::CLI11
                        texel::warnings)
  add_dependencies(${name} texel_shaders texel_oiio)
endfunction()
texel_add_sample(two-part-mapping two_part_mapping/main.cpp)
texel_add_sample(magnification magnification/main.cpp)
texel_add_sample(wrap-modes wrap_modes/main.cpp)
texel_add_sample(minification minification/main.cpp)
texel_add_sample(environment-mapping environment_mapping/main.cpp)
texel_add_sample(orange orange/main.cpp)
texel_add_sample(image-based-lighting image_based_lighting/main.cpp)
texel_add_sample(cube-map-uses cube_map_uses/main.cpp)
texel_add_sample(normal-baking normal_baking/main.cpp)
target_link_libraries(normal-baking PRIVATE texel::report)

install(TARGETS texel two-part-mapping magnification wrap-modes minification environment-mapping orange image-based-lighting
        cube-map-uses normal-baking RUNTIME DESTINATION bin)
