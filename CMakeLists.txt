cmake_minimum_required(VERSION 3.25)
project(gestalt-forest VERSION 0.1.0 LANGUAGES CXX)

# One static library (lib/) and one small executable per tool (tools/).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GF_BUILD_TESTS "Build the tests" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside std::string's own copy at -O3 (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(GF_SANITIZE)
  # vptr checks fire inside CGAL's own halfedge downcasts; the rest of UBSan stays on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian 12 packages only (scripts/install-deps).
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ml dnn)
# Debian's OpenImageIOTargets.cmake needs openimageio-tools (/usr/bin/iconvert) installed.
find_package(OpenImageIO REQUIRED)
find_package(embree 3 REQUIRED)
# CONFIG: CGAL puts a FindOpenMesh module on the module path that misses Debian's layout.
find_package(OpenMesh CONFIG REQUIRED)
find_package(Boost REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)

add_subdirectory(lib)
add_subdirectory(tools)

if(GF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
