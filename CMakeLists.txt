cmake_minimum_required(VERSION 3.25)
project(texel VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release or Debug)" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" TEXEL_IS_TOP_LEVEL)
option(TEXEL_BUILD_TESTS "Build texel's tests" ${TEXEL_IS_TOP_LEVEL})

# All programs land in build/bin; shaders are copied to build/share/texel/shaders,
# the same relative place an install puts them, so programs find them from any cwd.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Sanitizer and fuzzing builds (cmake/sanitize.sh builds both in build-sanitize with clang):
# TEXEL_SANITIZE instruments every target with AddressSanitizer, LeakSanitizer and
# UndefinedBehaviorSanitizer (any report aborts); TEXEL_FUZZ adds libFuzzer coverage and
# the fuzz targets in tests/fuzz (clang only).
option(TEXEL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TEXEL_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(TEXEL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TEXEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TEXEL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TexelDependencies)
include(TexelHelpers)

add_subdirectory(engine)
add_subdirectory(shaders)
add_subdirectory(samples)

if(TEXEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
