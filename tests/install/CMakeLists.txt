# A separate project built against an installed texel (cmake/install_test.sh): it finds
# the package, renders a built-in scene with texel::render and a glTF file through the
# engine's session (texel::session).
cmake_minimum_required(VERSION 3.25)
project(texel_install_test LANGUAGES CXX)
find_package(texel 0.1 REQUIRED)
add_executable(render_builtin main.cpp)
target_link_libraries(render_builtin PRIVATE texel::render)
target_compile_definitions(render_builtin PRIVATE TEXEL_PREFIX="${texel_INSTALL_PREFIX}")
add_executable(render_gltf render_gltf.cpp)
target_link_libraries(render_gltf PRIVATE texel::session)
target_compile_definitions(render_gltf PRIVATE TEXEL_PREFIX="${texel_INSTALL_PREFIX}")
