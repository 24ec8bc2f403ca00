include(GoogleTest)

# Environment every test runs in: lavapipe pinned, caches inside the build folder so
# runs are self-contained (Mesa's shader cache included).
set(TEXEL_TEST_ENV
  "TEXEL_DEVICE=llvmpipe"
  "TEXEL_CACHE_DIR=${PROJECT_BINARY_DIR}/test_cache/texel"
  "MESA_SHADER_CACHE_DIR=${PROJECT_BINARY_DIR}/test_cache/mesa")

# The project's own glTF test scenes (tests/scenes): a library for the GPU tests and a
# program that writes them all for a look.
add_library(texel_test_scenes STATIC scenes/gltf_writer.cpp scenes/test_scenes.cpp scenes/material_scenes.cpp scenes/hostile_inputs.cpp scenes/ktx2_writer.cpp)
target_include_directories(texel_test_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texel_test_scenes PUBLIC texel::image texel::core glm::glm PRIVATE texel::warnings zstd::libzstd_shared)
add_executable(texel-test-scenes scenes/main.cpp)
target_link_libraries(texel-test-scenes PRIVATE texel_test_scenes texel::warnings)
add_dependencies(texel-test-scenes texel_oiio)

# CPU-only tests: no Vulkan device needed.
add_executable(texel_unit_tests
  unit/core_test.cpp
  unit/progress_test.cpp
  unit/stats_test.cpp
  unit/math_test.cpp
  unit/quadratic_test.cpp
  unit/mapping_test.cpp
  unit/uv_generation_test.cpp
  unit/texture_load_test.cpp
  unit/texture_cache_test.cpp
  unit/codecs_test.cpp
  unit/ripmap_test.cpp
  unit/gltf_test.cpp
  unit/gltf_materials_test.cpp
  unit/gltf_hostile_test.cpp
  unit/gltf_compression_test.cpp
  unit/ktx2_test.cpp
  unit/uastc_test.cpp
  unit/etc1s_test.cpp
  unit/bc7_test.cpp
  unit/ktx2_write_test.cpp
  unit/tangents_test.cpp
  unit/normal_bake_test.cpp
  unit/image_test.cpp
  unit/scene_test.cpp
  unit/shader_test.cpp
  unit/cli_test.cpp
  unit/environment_test.cpp
  unit/surface_detail_test.cpp
  unit/ibl_test.cpp
  unit/highlight_cube_test.cpp)
target_link_libraries(texel_unit_tests PRIVATE texel::cli texel::shader texel::image texel::scene texel_test_scenes OpenImageIO::OpenImageIO PNG::PNG draco::draco meshoptimizer::meshoptimizer
                      GTest::gtest_main texel::warnings)
target_compile_definitions(texel_unit_tests PRIVATE
  TEXEL_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test_output/unit"
  TEXEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEXEL_ASSETS_DIR="${PROJECT_SOURCE_DIR}/tests/assets")
add_dependencies(texel_unit_tests texel_shaders texel_oiio)
gtest_discover_tests(texel_unit_tests PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}" LABELS unit)

# GPU tests on lavapipe, validation always on.
add_executable(texel_gpu_tests
  gpu/gpu_test_main.cpp
  gpu/gpu_fixture.cpp
  gpu/golden.cpp
  gpu/render_test.cpp
  gpu/context_test.cpp
  gpu/texture_test.cpp
  gpu/gpu_lab_test.cpp
  gpu/cli_fixture.cpp
  gpu/session_test.cpp
  gpu/cli_process_test.cpp
  gpu/cli_safety_test.cpp
  gpu/gltf_scene_test.cpp
  gpu/material_test.cpp
  gpu/fidelity_test.cpp
  gpu/shared_model_test.cpp
  gpu/pass_test.cpp
  gpu/uploads_test.cpp
  gpu/normal_bake_test.cpp
  gpu/encode_test.cpp
  gpu/cube_test.cpp
  gpu/tess_surface_test.cpp
  gpu/triplanar_test.cpp
  gpu/cli_batch_test.cpp
  gpu/stability_test.cpp
  gpu/environment_test.cpp
  gpu/cli_environment_test.cpp
  gpu/cli_texture_levels_test.cpp
  gpu/cli_limits_test.cpp
  gpu/surface_test.cpp
  gpu/ibl_test.cpp
  gpu/projector_test.cpp
  gpu/combination_test.cpp
  gpu/pairwise_test.cpp)
target_include_directories(texel_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texel_gpu_tests PRIVATE texel::cli texel::session texel::render texel::image texel::scene texel_test_scenes GTest::gtest
                      texel::warnings)
target_compile_definitions(texel_gpu_tests PRIVATE
  TEXEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEXEL_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  TEXEL_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test_output/gpu"
  TEXEL_CLI_PATH="$<TARGET_FILE:texel>"
  TEXEL_BIN_DIR="$<TARGET_FILE_DIR:texel>"
  TEXEL_ASSETS_DIR="${PROJECT_SOURCE_DIR}/tests/assets")
add_dependencies(texel_gpu_tests texel_oiio texel two-part-mapping magnification wrap-modes minification
                 environment-mapping orange image-based-lighting cube-map-uses normal-baking texel_shaders)
gtest_discover_tests(texel_gpu_tests PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}" LABELS gpu
                     DISCOVERY_TIMEOUT 60)

# The job-engine recipes of docs/at-scale.md, run as written (tests/scale).
add_test(NAME Scale.GnuParallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale/gnu_parallel.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Scale.GnuParallel PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}" LABELS scale)
add_test(NAME Scale.Slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale/slurm.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Scale.Slurm PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}" LABELS scale
                     SKIP_RETURN_CODE 77)

# Every texel command in README.md and docs/ runs as written (tests/docs).
add_test(NAME Docs.EveryTexelCommandRuns
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/doctest.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.EveryTexelCommandRuns PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}"
                     LABELS docs)

# texel's glTF checker against the Khronos glTF-Validator (tests/validator).
add_test(NAME GltfValidator.AgreesOrSaysWhy
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/validator/compare.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(GltfValidator.AgreesOrSaysWhy PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}"
                     LABELS validator SKIP_RETURN_CODE 77)

# texel report all --quick's index.html in headless Chromium (tests/browser).
add_test(NAME Browser.ReportPageLoadsInChromium
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_page.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Browser.ReportPageLoadsInChromium PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}"
                     LABELS browser SKIP_RETURN_CODE 77 RESOURCE_LOCK browser_packages)
# texel encode's KTX2 files read by three.js's KTX2Loader in the same Chromium: another
# reader's view of every level (tests/browser/ktx2_three.py).
add_test(NAME Browser.Ktx2FilesLoadInThreeJs
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/ktx2_three.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Browser.Ktx2FilesLoadInThreeJs PROPERTIES ENVIRONMENT "${TEXEL_TEST_ENV}"
                     LABELS browser SKIP_RETURN_CODE 77 RESOURCE_LOCK browser_packages)

# The layering, from what the compiler resolved (cmake/check_layers.py), and the seven ways
# an include used to get past the old textual check, each shown to fail (tests/layers).
add_test(NAME Layers.BuildDependencies
         COMMAND python3 ${PROJECT_SOURCE_DIR}/cmake/check_layers.py --build ${PROJECT_BINARY_DIR}
                 --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.BuildDependencies PROPERTIES LABELS layers)
add_test(NAME Layers.BypassesFail
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/bypass_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CXX_COMPILER})
set_tests_properties(Layers.BypassesFail PROPERTIES LABELS layers)
# Sizes (issue 30): no file over 600 lines nor function over 80 in engine/ and samples/, no
# test function over 120 (cmake/check_sizes.py), and the check itself reports what it must.
add_test(NAME Sizes.FilesAndFunctions
         COMMAND python3 ${PROJECT_SOURCE_DIR}/cmake/check_sizes.py --source-dir ${PROJECT_SOURCE_DIR})
add_test(NAME Sizes.ViolationsAreReported
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/sizes_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Sizes.FilesAndFunctions Sizes.ViolationsAreReported PROPERTIES LABELS layers)

add_subdirectory(fuzz)
