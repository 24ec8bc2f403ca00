# Every dependency comes from a Debian 12 package (see cmake/install_deps.sh).

# glslang's exported targets reference Threads::Threads, so Threads must be found first.
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
if(TEXEL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Debian's OpenImageIO target lists /usr/include/opencv4, which only exists when
# OpenCV is installed; a missing interface include directory fails CMake's generate step.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_includes)
  list(FILTER _oiio_includes EXCLUDE REGEX "opencv")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
endif()
