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

# texel_add_library(NAME SOURCES ... DEPS ... PRIVATE_DEPS ...): one library target per
# engine layer, with an alias texel::NAME. Its include root is its own folder in the build
# tree, build/include/layers/NAME, holding one link (NAME -> engine/NAME), so a target sees
# the headers of the layers it links and no others: an include of a layer it does not
# depend on does not compile ("core/result.hpp" is found through texel::core's root).
# Each is installed (lib/, headers under include/texel/) and exported as texel::NAME in
# the CMake package (cmake/texelConfig.cmake.in).
set(TEXEL_LAYER_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include/layers)
function(texel_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(root ${TEXEL_LAYER_INCLUDE_ROOT}/${name})
  file(MAKE_DIRECTORY ${root})
  if(NOT IS_SYMLINK ${root}/${name})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/engine/${name} ${root}/${name} SYMBOLIC)
  endif()
  add_library(texel_${name} STATIC ${ARG_SOURCES})
  add_library(texel::${name} ALIAS texel_${name})
  target_include_directories(texel_${name} PUBLIC
    $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:include/texel>)
  target_compile_features(texel_${name} PUBLIC cxx_std_20)
  target_link_libraries(texel_${name} PUBLIC ${ARG_DEPS} PRIVATE texel::warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(texel_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}
                        TEXEL_PRIVATE_DEPS "${ARG_PRIVATE_DEPS}")
  install(TARGETS texel_${name} EXPORT texelTargets ARCHIVE DESTINATION lib)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/${name}/ DESTINATION include/texel/${name}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()

# texel_check_headers(NAME): compiles every header of engine/NAME alone (one generated
# translation unit each, build/header_checks/NAME/), with what the layer itself compiles
# with: so each header is self-contained, cannot include a layer NAME does not depend on,
# and its resolved includes reach the build's dependency log, which cmake/check_layers.sh
# reads. Call it after the layer's target is complete (private include folders added).
function(texel_check_headers name)
  file(GLOB headers RELATIVE ${PROJECT_SOURCE_DIR}/engine/${name} CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/engine/${name}/*.hpp ${PROJECT_SOURCE_DIR}/engine/${name}/*.h
       ${PROJECT_SOURCE_DIR}/engine/${name}/*.hh ${PROJECT_SOURCE_DIR}/engine/${name}/*.inl)
  set(sources "")
  foreach(header IN LISTS headers)
    set(source ${PROJECT_BINARY_DIR}/header_checks/${name}/${header}.cpp)
    set(text "#include \"${name}/${header}\"\n")
    if(EXISTS ${source})
      file(READ ${source} old)
    else()
      set(old "")
    endif()
    if(NOT old STREQUAL text)
      file(WRITE ${source} "${text}")
    endif()
    list(APPEND sources ${source})
  endforeach()
  add_library(texel_${name}_headers OBJECT ${sources})
  get_target_property(private_deps texel_${name} TEXEL_PRIVATE_DEPS)
  target_link_libraries(texel_${name}_headers PRIVATE texel_${name} texel::warnings ${private_deps})
  target_include_directories(texel_${name}_headers PRIVATE
    $<TARGET_PROPERTY:texel_${name},INCLUDE_DIRECTORIES>)
  target_compile_definitions(texel_${name}_headers PRIVATE
    $<TARGET_PROPERTY:texel_${name},COMPILE_DEFINITIONS>)
endfunction()

# The warnings target travels with the static libraries (a private link dependency of
# each), so it is exported too; it carries no usage requirements a user sees.
set_target_properties(texel_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS texel_warnings EXPORT texelTargets)
