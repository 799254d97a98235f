cmake_minimum_required(VERSION 3.25)
project(gestalt-forest VERSION 0.1.0 LANGUAGES CXX)

# One static library (lib/) and one small executable per tool (tools/).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(GF_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz)" OFF)
# The fuzz build has no build type: it sets its own flags (-O1 -g, below).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND NOT GF_FUZZ)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GF_BUILD_TESTS "Build the tests" ON)
option(GF_WERROR "Treat compiler warnings as errors (CI sets it)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(GF_WERROR)
  add_compile_options(-Werror)
endif()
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
if(GF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GF_FUZZ needs clang: CC=clang CXX=clang++ cmake -S . -B build-fuzz -DGF_FUZZ=ON")
  endif()
  # Coverage hooks for libFuzzer, ASan and UBSan everywhere (UB aborts, so the
  # fuzzer sees it); the harnesses add libFuzzer's main (tests/fuzz). vptr as
  # in GF_SANITIZE; _GLIBCXX_ASSERTIONS checks operator[] of std containers.
  add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize=vptr -fno-sanitize-recover=undefined -D_GLIBCXX_ASSERTIONS)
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
# Coordinate systems (adapters/proj_crs.cpp) and GIS formats (adapters/gdal_*.cpp).
find_package(PROJ CONFIG REQUIRED)
find_package(GDAL CONFIG REQUIRED)
# libtiff, which OpenImageIO and GDAL share: adapters/gdal_common.h lends
# GDAL the library's message handlers only while GDAL works.
find_package(TIFF REQUIRED)

add_subdirectory(lib)
add_subdirectory(tools)

if(GF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
