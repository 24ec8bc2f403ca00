# The texel CLI. Argument parsing lives in a library so unit tests can check it without
# a GPU.
add_library(texel_cli STATIC texel/cli_options.cpp texel/commands.cpp)
add_library(texel::cli ALIAS texel_cli)
target_include_directories(texel_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texel_cli PUBLIC texel::render texel::image texel::scene CLI11::CLI11
                      PRIVATE texel::warnings)

add_executable(texel texel/main.cpp)
target_link_libraries(texel PRIVATE texel::cli texel::warnings)
add_dependencies(texel texel_shaders)
install(TARGETS texel RUNTIME DESTINATION bin)
