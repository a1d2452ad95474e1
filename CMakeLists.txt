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
if(FORESIGHT_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORESIGHT_BUILD_FUZZ needs clang (CXX=clang++)")
endif()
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

include(GNUInstallDirs)
set(FORESIGHT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The library: everything but the front ends (the command, its live page's server, the Python
# module). Sources are listed by directory so that
# a new concept is one new file pair, not a CMake edit.
file(GLOB_RECURSE FORESIGHT_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER FORESIGHT_LIB_SOURCES EXCLUDE REGEX "/src/(cli|python|serve)/")
# Compiled once, into an object library that makes two libraries:
# - foresight, shared and installed: what a program of the public API links. Its public headers
#   (include/foresight/) show only the standard library, so such a program needs none of its
#   dependencies' headers or libraries; it exports only what they declare FORESIGHT_API (symbols
#   are hidden by default), and it finds the shipped files relative to itself
#   (src/io/shipped_files.cpp), in the build tree as once installed.
# - foresight_internal, static and not installed: the same objects, with src/ and the
#   dependencies as usage requirements, for what reaches into the internals: the command, the
#   Python module, the tests, the bench and the fuzzers.
add_library(foresight_objects OBJECT ${FORESIGHT_LIB_SOURCES})
set_target_properties(foresight_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# FORESIGHT_API (build/include/foresight/export.hpp, installed beside the public headers): what
# the public headers declare with it is exported, everything else is hidden.
include(GenerateExportHeader)
generate_export_header(foresight_objects BASE_NAME foresight EXPORT_MACRO_NAME FORESIGHT_API
  EXPORT_FILE_NAME ${CMAKE_BINARY_DIR}/include/foresight/export.hpp)
target_compile_features(foresight_objects PUBLIC cxx_std_17)
target_include_directories(foresight_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_BINARY_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src ${urdfdom_INCLUDE_DIRS})
target_include_directories(foresight_objects SYSTEM PRIVATE ${FORESIGHT_BULLET_INCLUDE_DIR})
target_compile_definitions(foresight_objects PRIVATE BT_USE_DOUBLE_PRECISION)
# No errno from math functions (nothing reads it) and no floating-point traps (none are enabled):
# sqrt becomes one instruction on the hot paths. Neither option changes a result's bits. Calls
# inside the library go straight to their functions, not through the PLT (no interposition).
target_compile_options(foresight_objects PRIVATE ${FORESIGHT_WARNINGS} -fno-math-errno
  -fno-trapping-math -fno-semantic-interposition)
# The libraries it uses inside: what the internal library passes on, and the shared one hides.
set(FORESIGHT_INTERNAL_DEPENDENCIES Eigen3::Eigen ${urdfdom_LIBRARIES} assimp::assimp yaml-cpp
  Ceres::ceres ${FORESIGHT_BULLET_LIBRARIES} nlohmann_json::nlohmann_json)
target_link_libraries(foresight_objects PRIVATE Threads::Threads ${FORESIGHT_INTERNAL_DEPENDENCIES})

add_library(foresight SHARED $<TARGET_OBJECTS:foresight_objects>)
add_library(foresight::foresight ALIAS foresight)
set_target_properties(foresight PROPERTIES LINKER_LANGUAGE CXX)
target_compile_features(foresight PUBLIC cxx_std_17)
set_target_properties(foresight PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
target_include_directories(foresight
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(foresight
  PUBLIC Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} ${FORESIGHT_INTERNAL_DEPENDENCIES})
target_link_options(foresight PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/foresight.map)
set_property(TARGET foresight APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/foresight.map)

add_library(foresight_internal STATIC $<TARGET_OBJECTS:foresight_objects>)
set_target_properties(foresight_internal PROPERTIES LINKER_LANGUAGE CXX)
target_compile_features(foresight_internal PUBLIC cxx_std_17)
target_include_directories(foresight_internal
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include
         ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(foresight_internal
  PUBLIC Threads::Threads ${CMAKE_DL_LIBS} ${FORESIGHT_INTERNAL_DEPENDENCIES})
# g++ warns (-Wsubobject-linkage) when a class of this file holds file-local types and the
# file is compiled as part of a unity batch, so it is compiled alone.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/bullet/rigid_body_simulator.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Where the shipped files (models, calibration, scripts, sample data, the live page in web/) are:
# DATADIR/foresight in the nearest folder above the library or program that holds the library's
# code (PREFIX for PREFIX/lib/libforesight.so, PREFIX/bin/foresight and the installed Python
# module alike). The build tree mirrors the installed layout with links to the source folders,
# so the same relative path serves both.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/io/shipped_files.cpp PROPERTIES
  COMPILE_DEFINITIONS FORESIGHT_DATA_DIR="${CMAKE_INSTALL_DATADIR}/foresight")
set(FORESIGHT_SHIPPED_FOLDERS models calibration scripts data web)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/foresight)
foreach(folder ${FORESIGHT_SHIPPED_FOLDERS})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder}
    ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/foresight/${folder} SYMBOLIC)
endforeach()

# The speed-versus-accuracy suite (bench/suite/): its own library, which the `bench` verb and
# the tests link; it writes its JSON with nlohmann_json (which the library uses only for sweeps).
# -DFORESIGHT_BUILD_BENCH=OFF builds no bench code: no suite, and a `bench` verb that says so
# (src/cli/verb_bench_absent.cpp); the tests of the suite and of the verb are not built.
if(FORESIGHT_BUILD_BENCH)
  file(GLOB FORESIGHT_SUITE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/suite/*.cpp)
  add_library(foresight_bench_suite ${FORESIGHT_SUITE_SOURCES})
  target_include_directories(foresight_bench_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  target_compile_options(foresight_bench_suite PRIVATE ${FORESIGHT_WARNINGS})
  target_link_libraries(foresight_bench_suite PUBLIC foresight_internal)
endif()

# The command.
# The command's verbs (src/cli) and the live page's server (src/serve, the layer under it).
file(GLOB FORESIGHT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/serve/*.cpp)
if(FORESIGHT_BUILD_BENCH)
  list(FILTER FORESIGHT_CLI_SOURCES EXCLUDE REGEX "/verb_bench_absent\\.cpp$")
else()
  list(FILTER FORESIGHT_CLI_SOURCES EXCLUDE REGEX "/verb_bench\\.cpp$")
endif()
add_executable(foresight_cli ${FORESIGHT_CLI_SOURCES})
# All its files in one unity batch: each includes CLI11, whose inline code a batch compiles once
# (a fresh build: 34 s of compiling instead of 79 s in Release, 50 s instead of 88 s sanitized).
set_target_properties(foresight_cli PROPERTIES OUTPUT_NAME foresight UNITY_BUILD_BATCH_SIZE 32)
target_include_directories(foresight_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(foresight_cli PRIVATE ${FORESIGHT_WARNINGS})
target_link_libraries(foresight_cli PRIVATE foresight_internal CLI11::CLI11
  $<$<BOOL:${FORESIGHT_BUILD_BENCH}>:foresight_bench_suite>)
# detect --follow --serve's HTTP server (src/serve/live_server.cpp, the one file that includes
# it): Debian's libcpp-httplib-dev, a compiled library found through pkg-config. That file is
# compiled alone, so httplib's header stays out of the command's unity batch.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
target_link_libraries(foresight_cli PRIVATE PkgConfig::CPPHTTPLIB)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/serve/live_server.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The Python module (src/python/module.cpp): built whenever pybind11 and Python's development
# files are found (Debian: pybind11-dev, python3-dev; at run time python3-numpy and python3-yaml)
# into build/python/, so that PYTHONPATH=build/python finds it. Debian's own Python is preferred:
# its NumPy is Debian's. Not in a sanitizer build (an instrumented module needs an instrumented
# interpreter).
option(FORESIGHT_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
set(FORESIGHT_PYTHON_MODULE OFF)
if(FORESIGHT_BUILD_PYTHON AND NOT FORESIGHT_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(FORESIGHT_PYTHON_MODULE ON)
    pybind11_add_module(foresight_python MODULE NO_EXTRAS src/python/module.cpp)
    set_target_properties(foresight_python PROPERTIES OUTPUT_NAME foresight
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    target_compile_options(foresight_python PRIVATE ${FORESIGHT_WARNINGS})
    # The library inside the module, which exports only its PyInit_ function.
    target_link_libraries(foresight_python PRIVATE foresight_internal)
    target_link_options(foresight_python PRIVATE -Wl,--exclude-libs,ALL)
    install(TARGETS foresight_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
  else()
    message(STATUS "foresight: no pybind11 (Debian pybind11-dev): the Python module is not built")
  endif()
endif()

# Installed: cmake --install build --prefix P gives P/bin/foresight, the library, its public
# headers, P/share/foresight (models, calibration, plotting scripts, sample data, the live page),
# the CMake package foresight::foresight (find_package(foresight)) and foresight.pc.
install(TARGETS foresight EXPORT foresightTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS foresight_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public headers only (the internal ones are in src/), and the generated export macro.
install(DIRECTORY include/foresight ${CMAKE_BINARY_DIR}/include/foresight
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models calibration web DESTINATION ${CMAKE_INSTALL_DATADIR}/foresight)
install(DIRECTORY data/sample DESTINATION ${CMAKE_INSTALL_DATADIR}/foresight/data)
install(FILES scripts/plot_figures.py scripts/plot_bench.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/foresight/scripts)
include(CMakePackageConfigHelpers)
install(EXPORT foresightTargets NAMESPACE foresight::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foresight)
configure_package_config_file(cmake/foresightConfig.cmake.in
  ${CMAKE_BINARY_DIR}/foresightConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foresight)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/foresightConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/foresightConfig.cmake
  ${CMAKE_BINARY_DIR}/foresightConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/foresight)
# The .pc file names its prefix relative to where it lies, so the installed tree can be moved.
file(RELATIVE_PATH FORESIGHT_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/foresight.pc.in ${CMAKE_BINARY_DIR}/foresight.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/foresight.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(FORESIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FORESIGHT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FORESIGHT_BUILD_FUZZ OR FORESIGHT_SANITIZE)
  add_subdirectory(fuzz)
endif()
