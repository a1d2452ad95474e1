cmake_minimum_required(VERSION 3.22)
project(foresight VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FORESIGHT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORESIGHT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FORESIGHT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FORESIGHT_BUILD_FUZZ "Build the libFuzzer targets (clang; implies FORESIGHT_SANITIZE)" OFF)
if(FORESIGHT_BUILD_FUZZ)
  set(FORESIGHT_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(FORESIGHT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Unity builds (each target's sources compiled in batches of eight) halve a fresh build: the
# heavy third-party headers (Eigen, Bullet, Ceres, CLI11, GoogleTest) are parsed and their inline
# code generated once a batch instead of once a file. File-local names must therefore be unique
# within a target. -DFORESIGHT_UNITY_BUILD=OFF gives the file-by-file build.
option(FORESIGHT_UNITY_BUILD "Compile each target's sources in batches" ON)
if(FORESIGHT_UNITY_BUILD AND NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres REQUIRED)
# Bullet in double precision: Debian's libbullet-dev ships the -float64 builds beside the float
# ones. Millimetre contacts over a 0.8 m arena and long runs want double; Bullet types never
# leave src/sim/bullet/, so the define stays private to the library.
set(FORESIGHT_BULLET_LIBRARIES)
foreach(lib BulletDynamics BulletCollision LinearMath)
  find_library(FORESIGHT_${lib}_LIBRARY NAMES ${lib}-float64 REQUIRED)
  list(APPEND FORESIGHT_BULLET_LIBRARIES ${FORESIGHT_${lib}_LIBRARY})
endforeach()
find_path(FORESIGHT_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)

set(FORESIGHT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The library: everything but the command's entry point. Sources are listed by directory so that
# a new concept is one new file pair, not a CMake edit.
file(GLOB_RECURSE FORESIGHT_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER FORESIGHT_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(foresight ${FORESIGHT_LIB_SOURCES})
add_library(foresight::foresight ALIAS foresight)
target_include_directories(foresight
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${urdfdom_INCLUDE_DIRS})
target_include_directories(foresight SYSTEM PRIVATE ${FORESIGHT_BULLET_INCLUDE_DIR})
target_compile_definitions(foresight PRIVATE BT_USE_DOUBLE_PRECISION)
# No errno from math functions (nothing reads it) and no floating-point traps (none are enabled):
# sqrt becomes one instruction on the hot paths. Neither option changes a result's bits.
target_compile_options(foresight PRIVATE ${FORESIGHT_WARNINGS} -fno-math-errno -fno-trapping-math)
target_link_libraries(foresight
  PUBLIC Threads::Threads
  PRIVATE Eigen3::Eigen ${urdfdom_LIBRARIES} assimp::assimp yaml-cpp Ceres::ceres
          ${FORESIGHT_BULLET_LIBRARIES})
# g++ warns (-Wsubobject-linkage) when a class of this file holds file-local types and the
# file is compiled as part of a unity batch, so it is compiled alone.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/bullet/rigid_body_simulator.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Where the shipped models, calibration and scripts are (src/io/shipped_files.cpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/io/shipped_files.cpp PROPERTIES
  COMPILE_DEFINITIONS FORESIGHT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The speed-versus-accuracy suite (bench/suite/): its own library, which the `bench` verb and
# the tests link; it writes its JSON with nlohmann_json, which the library itself does not use.
file(GLOB FORESIGHT_SUITE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/suite/*.cpp)
add_library(foresight_bench_suite ${FORESIGHT_SUITE_SOURCES})
target_include_directories(foresight_bench_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_compile_options(foresight_bench_suite PRIVATE ${FORESIGHT_WARNINGS})
target_link_libraries(foresight_bench_suite PUBLIC foresight::foresight
  PRIVATE nlohmann_json::nlohmann_json)

# The command.
file(GLOB FORESIGHT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(foresight_cli ${FORESIGHT_CLI_SOURCES})
set_target_properties(foresight_cli PROPERTIES OUTPUT_NAME foresight)
target_include_directories(foresight_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(foresight_cli PRIVATE ${FORESIGHT_WARNINGS})
target_link_libraries(foresight_cli PRIVATE foresight::foresight foresight_bench_suite CLI11::CLI11
  nlohmann_json::nlohmann_json)

if(FORESIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FORESIGHT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FORESIGHT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
