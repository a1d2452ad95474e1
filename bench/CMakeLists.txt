# Benchmarks. foresight_bench: the Google Benchmark micro-benchmarks (bench/micro/*_bench.cpp).
# The suite itself (bench/suite/) is built by the top-level CMakeLists.txt: the `bench` verb links it.
# The MuJoCo peer (bench/peer/) is a benchmark dependency only: neither the library nor
# the `foresight` command links MuJoCo. When Debian's libmujoco-dev is absent the peer is left
# out with a message and everything else still builds.
find_package(benchmark REQUIRED)
# Debian's libmujoco-dev 2.2.2 ships a CMake package whose target names a qhull include directory
# that Debian does not install (CMake then refuses the target), so find the header and library.
option(FORESIGHT_MUJOCO_PEER "Build the MuJoCo peer benchmarks when MuJoCo is installed" ON)
set(mujoco_FOUND FALSE)
if(FORESIGHT_MUJOCO_PEER)
  find_path(FORESIGHT_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(FORESIGHT_MUJOCO_LIBRARY NAMES mujoco)
endif()
if(FORESIGHT_MUJOCO_PEER AND FORESIGHT_MUJOCO_INCLUDE_DIR AND FORESIGHT_MUJOCO_LIBRARY)
  add_library(foresight_mujoco UNKNOWN IMPORTED)
  set_target_properties(foresight_mujoco PROPERTIES
    IMPORTED_LOCATION ${FORESIGHT_MUJOCO_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${FORESIGHT_MUJOCO_INCLUDE_DIR})
  set(mujoco_FOUND TRUE)
endif()

set(FORESIGHT_BENCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

file(GLOB FORESIGHT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*_bench.cpp)
list(FILTER FORESIGHT_BENCH_SOURCES EXCLUDE REGEX "/mujoco_[^/]*$")
add_executable(foresight_bench ${FORESIGHT_BENCH_SOURCES})
target_include_directories(foresight_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(foresight_bench PRIVATE ${FORESIGHT_BENCH_WARNINGS})
target_link_libraries(foresight_bench PRIVATE foresight_internal benchmark::benchmark_main)

if(mujoco_FOUND)
  message(STATUS "MuJoCo found: building the MuJoCo peer benchmarks")
  add_library(foresight_mujoco_peer_lib STATIC ${CMAKE_CURRENT_SOURCE_DIR}/peer/mujoco_peer.cpp)
  # A class of this file holds file-local types: g++ warns when it is compiled in a unity batch.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/peer/mujoco_peer.cpp
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_include_directories(foresight_mujoco_peer_lib PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(foresight_mujoco_peer_lib PRIVATE ${FORESIGHT_BENCH_WARNINGS})
  target_link_libraries(foresight_mujoco_peer_lib PUBLIC foresight_internal foresight_mujoco)
  target_sources(foresight_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/micro/mujoco_bench.cpp)
  target_link_libraries(foresight_bench PRIVATE foresight_mujoco_peer_lib)
  # The peer's row of the speed-versus-accuracy table: the peer and foresight's `dynamic` preset
  # at equal rays, timed in the same run (see bench/results/README.md).
  add_executable(foresight_mujoco_peer ${CMAKE_CURRENT_SOURCE_DIR}/peer/mujoco_peer_main.cpp)
  target_compile_options(foresight_mujoco_peer PRIVATE ${FORESIGHT_BENCH_WARNINGS})
  target_link_libraries(foresight_mujoco_peer PRIVATE foresight_mujoco_peer_lib foresight_bench_suite
    nlohmann_json::nlohmann_json CLI11::CLI11)
else()
  message(STATUS "MuJoCo not found (Debian: libmujoco-dev) or FORESIGHT_MUJOCO_PEER off: the MuJoCo "
                 "peer benchmarks are skipped")
endif()
