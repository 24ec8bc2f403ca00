# The fuzzers' seed corpus generator (built with the tests, so it never rots) and, with
# TEXEL_FUZZ (clang), the libFuzzer targets. cmake/sanitize.sh builds and runs them.
add_executable(texel-fuzz-seeds make_seeds.cpp)
target_link_libraries(texel-fuzz-seeds PRIVATE texel_test_scenes texel::image JPEG::JPEG texel::warnings)
target_compile_definitions(texel-fuzz-seeds PRIVATE TEXEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TEXEL_FUZZ)
  function(texel_add_fuzzer name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN} texel::warnings)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(${name} texel_oiio)
  endfunction()
  texel_add_fuzzer(fuzz-gltf fuzz_gltf.cpp texel::scene texel::image)
  texel_add_fuzzer(fuzz-image fuzz_image.cpp texel::image)
  texel_add_fuzzer(fuzz-cli fuzz_cli.cpp texel::cli)
endif()
