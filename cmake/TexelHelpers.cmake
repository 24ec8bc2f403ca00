# Warnings and language level for texel's own targets only (never for dependencies).
add_library(texel_warnings INTERFACE)
add_library(texel::warnings ALIAS texel_warnings)
target_compile_features(texel_warnings INTERFACE cxx_std_20)
# -Wno-missing-field-initializers: Vulkan structs are written `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}`,
# which value-initialises every other member; -Wextra would flag each of them.
target_compile_options(texel_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic -Wno-missing-field-initializers>)
# CI builds with TEXEL_WERROR=ON (cmake/bootstrap.sh reads it from the environment), so a
# new warning in texel's own code fails it; a user's build with another compiler only
# warns. Never part of the installed package's usage requirements.
option(TEXEL_WERROR "Treat warnings in texel's own code as errors" OFF)
if(TEXEL_WERROR)
  target_compile_options(texel_warnings INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()

# texel_add_library(NAME SOURCES ... DEPS ...): one library target per engine layer,
# with an alias texel::NAME and engine/ as the include root ("core/result.hpp").
# Each is installed (lib/, headers under include/texel/) and exported as texel::NAME in
# the CMake package (cmake/texelConfig.cmake.in).
function(texel_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(texel_${name} STATIC ${ARG_SOURCES})
  add_library(texel::${name} ALIAS texel_${name})
  target_include_directories(texel_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine> $<INSTALL_INTERFACE:include/texel>)
  target_compile_features(texel_${name} PUBLIC cxx_std_20)
  target_link_libraries(texel_${name} PUBLIC ${ARG_DEPS} PRIVATE texel::warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(texel_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  install(TARGETS texel_${name} EXPORT texelTargets ARCHIVE DESTINATION lib)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/${name}/ DESTINATION include/texel/${name}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()

# The warnings target travels with the static libraries (a private link dependency of
# each), so it is exported too; it carries no usage requirements a user sees.
set_target_properties(texel_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS texel_warnings EXPORT texelTargets)
