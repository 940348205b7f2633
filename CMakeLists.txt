cmake_minimum_required(VERSION 3.22)
project(formica VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the grid engine's speed is part of its contract.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(FORMICA_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(FORMICA_BUILD_TESTS "Build the tests" ON)
option(FORMICA_BUILD_BENCH "Build the benchmarks" ON)
option(FORMICA_BUILD_PYTHON "Build the Python module (src/python; pybind11 from Debian)" ON)

# Floating-point flags are fixed for reproducibility: no -ffast-math, no FMA
# contraction, no -march=native. The same seed must give the same bits on every
# machine that runs this build. (-fno-math-errno changes no value: it only
# lets sqrt compile to one instruction without setting errno.)
# formica_add_plugin (cmake/formicaPlugin.cmake) gives plug-ins built outside the
# tree the same floating-point flags.
set(FORMICA_FP_FLAGS -ffp-contract=off -fno-fast-math -fno-math-errno)
add_compile_options(${FORMICA_FP_FLAGS} -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(FORMICA_WERROR)
  add_compile_options(-Werror)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# No source-tree path in the binaries: __FILE__ (in internal-error messages) is relative to
# the source tree, so an installed formica names nothing of its clone.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
# Every library is position-independent, so that the Python module (src/python), a shared
# object, can link the same static libraries the executable does; -fno-semantic-interposition
# keeps calls inside them direct and inlinable, as in a non-PIC build (bench/grid_bench:
# docs/python.md, "Cost").
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

# The data an installed formica finds beside itself, <prefix>/share/formica (worlds, models,
# docs, the figure scripts: src/core/data_dir.h); the build tree has the same folder,
# linking to the source tree's, so build/bin/formica finds them the same way.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/formica)
foreach(_formica_data worlds models scripts docs)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_formica_data} ${PROJECT_BINARY_DIR}/share/formica/${_formica_data} SYMBOLIC)
endforeach()

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
find_package(Pagmo REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # traces' .csv.gz (app/trace_writer.cc)

# Bullet in double precision. Debian ships both builds; `pkg-config bullet` and the
# plain BulletConfig.cmake give the float one, and mixing the two corrupts memory,
# so the float64 config is asked for by name and its definition checked.
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)
if(NOT BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "Bullet config ${Bullet_CONFIG} is not the double-precision build")
endif()
add_library(formica_bullet INTERFACE)
target_compile_definitions(formica_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_include_directories(formica_bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
foreach(lib BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
  find_library(FORMICA_LIB_${lib} ${lib} PATHS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} NO_DEFAULT_PATH REQUIRED)
  target_link_libraries(formica_bullet INTERFACE ${FORMICA_LIB_${lib}})
endforeach()

# URDF parsing (urdfdom) and an XML pre-check (tinyxml2), through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

# Off-screen rendering (OSMesa, core profile), meshes (assimp), PNG (libpng), MP4
# (FFmpeg's libraries) and the tag family and detector (apriltag + apriltag-utils).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# OSMesa and FFmpeg's libraries are opened (dlopen of their sonames, read here) when
# first used rather than linked: OSMesa brings llvmpipe (relocating LLVM cost every
# process about 70 ms at start-up) and libavformat 126 more libraries, rendering or
# not (src/render/gl.cc, src/render/video_writer.cc).
find_program(FORMICA_OBJDUMP NAMES objdump REQUIRED)
function(formica_soname out name)
  find_library(FORMICA_LIB_${out} NAMES ${name} HINTS ${ARGN} REQUIRED)
  execute_process(COMMAND ${FORMICA_OBJDUMP} -p ${FORMICA_LIB_${out}} OUTPUT_VARIABLE dynamic ERROR_QUIET)
  string(REGEX MATCH "SONAME +([^\n ]+)" line "${dynamic}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "cannot read the SONAME of ${FORMICA_LIB_${out}} with ${FORMICA_OBJDUMP} -p")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
formica_soname(FORMICA_OSMESA_SONAME OSMesa ${OSMESA_LIBRARY_DIRS})
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
formica_soname(FORMICA_AVFORMAT_SONAME avformat ${LIBAV_LIBRARY_DIRS})
formica_soname(FORMICA_AVCODEC_SONAME avcodec ${LIBAV_LIBRARY_DIRS})
formica_soname(FORMICA_SWSCALE_SONAME swscale ${LIBAV_LIBRARY_DIRS})
formica_soname(FORMICA_AVUTIL_SONAME avutil ${LIBAV_LIBRARY_DIRS})
message(STATUS "Opened when first used: ${FORMICA_OSMESA_SONAME}, ${FORMICA_AVFORMAT_SONAME}, "
               "${FORMICA_AVCODEC_SONAME}, ${FORMICA_SWSCALE_SONAME}, ${FORMICA_AVUTIL_SONAME}")
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
find_library(FORMICA_LIB_APRILTAG_UTILS apriltag-utils REQUIRED)

# Evaluation across processes and machines (OpenMPI's C API, called from C++;
# the deprecated C++ bindings are not used).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_program(FORMICA_MPIEXEC NAMES mpirun mpiexec)

# Version string for manifests and --version: `git describe` of the commit built,
# found at every build (not at configure time) by a small script that rewrites
# one generated file only when the description changed.
set(FORMICA_VERSION_CC ${CMAKE_BINARY_DIR}/generated/formica_version.cc)
add_custom_target(formica_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${FORMICA_VERSION_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${FORMICA_VERSION_CC}
  COMMENT "formica version: git describe"
  VERBATIM)

include(cmake/FormicaTest.cmake)
if(FORMICA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(src/core)
add_subdirectory(src/grid)
add_subdirectory(src/vision)
add_subdirectory(src/render)
add_subdirectory(src/physics)
add_subdirectory(plugins)
add_subdirectory(src/ga)
add_subdirectory(src/experiments)
add_subdirectory(src/app)
if(FORMICA_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

include(cmake/formicaPackage.cmake)

if(FORMICA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FORMICA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
