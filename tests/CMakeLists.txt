find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE FORESIGHT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT FORESIGHT_BUILD_BENCH)
  # No suite to test: its tests (tests/bench/bench_*_test.cpp) and the bench verb's are not built.
  list(FILTER FORESIGHT_TEST_SOURCES EXCLUDE REGEX "/bench/bench_[^/]*_test\\.cpp$")
endif()
if(FORESIGHT_SANITIZE)
  # It counts allocations by replacing malloc and operator new, which the sanitizers own.
  list(FILTER FORESIGHT_TEST_SOURCES EXCLUDE REGEX "/no_allocation_test\\.cpp$")
endif()
# Every test file goes into one program, tests/foresight_tests (one link and one unity build
# instead of 40; run a part with --gtest_filter). -DFORESIGHT_ONE_TEST_PROGRAM=OFF makes one
# program a file instead, named after it.
option(FORESIGHT_ONE_TEST_PROGRAM "Build the GoogleTest suite as one program" ON)
function(foresight_test_program name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  # The tests' own code is compiled for a quicker build (what they test is the library, compiled
  # as it ships): -O1 (-O0 makes the tests' own loops slower than the build it saves).
  target_compile_options(${name} PRIVATE -O1)
  # Batches of 32 files: each batch parses GoogleTest and the library's headers once.
  set_target_properties(${name} PROPERTIES UNITY_BUILD_BATCH_SIZE 32)
  target_link_libraries(${name} PRIVATE foresight_internal GTest::gtest_main
    $<$<BOOL:${FORESIGHT_BUILD_BENCH}>:foresight_bench_suite>)
  target_compile_definitions(${name} PRIVATE
    FORESIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORESIGHT_CLI_PATH="$<TARGET_FILE:foresight_cli>"
    FORESIGHT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    FORESIGHT_BENCH=$<BOOL:${FORESIGHT_BUILD_BENCH}>)
  # The CLI tests run the command: its link waits for the command (not its compiling, which
  # add_dependencies would hold back until the command is linked).
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:foresight_cli>)
  # The tests and the commands they run keep their mesh cache in the build tree, not the user's.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "FORESIGHT_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
endfunction()
if(FORESIGHT_ONE_TEST_PROGRAM)
  # The allocation test replaces the program's allocator, so it stays a program of its own.
  set(alone ${FORESIGHT_TEST_SOURCES})
  list(FILTER alone INCLUDE REGEX "/no_allocation_test\\.cpp$")
  list(FILTER FORESIGHT_TEST_SOURCES EXCLUDE REGEX "/no_allocation_test\\.cpp$")
  foresight_test_program(foresight_tests ${FORESIGHT_TEST_SOURCES})
  if(alone)
    foresight_test_program(no_allocation_test ${alone})
    set_target_properties(no_allocation_test PROPERTIES UNITY_BUILD OFF)
  endif()
else()
  foreach(src ${FORESIGHT_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    foresight_test_program(${name} ${src})
  endforeach()
endif()

# The installed package, with the example built out of tree against it (not under the
# sanitizers: a program linking the instrumented library would need their runtime too).
if(NOT FORESIGHT_SANITIZE)
  add_test(NAME Install.TheExampleBuildsOutOfTreeAgainstTheMovedInstallAndAgreesWithTheCommand
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(Install.TheExampleBuildsOutOfTreeAgainstTheMovedInstallAndAgreesWithTheCommand
    PROPERTIES ENVIRONMENT "FORESIGHT_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
endif()

# The layering: folders are layers and includes point only down (scripts/check-layers), and the
# check fails on each kind of violation planted into a copy of the tree.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layering.IncludesPointDown
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME Layering.CheckFailsOnPlantedViolations
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers_test.py)

# The Python module, against the command (tests/python; pytest from Debian's python3-pytest).
if(FORESIGHT_PYTHON_MODULE)
  add_test(NAME Python.TheModuleGivesTheCommandsBits
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.TheModuleGivesTheCommandsBits PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FORESIGHT_CLI=$<TARGET_FILE:foresight_cli>;FORESIGHT_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
endif()

# The sweep engines (docs/sweep.md): GNU parallel, and a real single-node Slurm started by the
# test (skipped, saying why, where it cannot be started). Not under the sanitizers: they run the
# same jobs as the serial run, which the sanitized suite covers.
if(NOT FORESIGHT_SANITIZE)
  add_test(NAME Engines.GnuParallelGivesTheSerialRunsBits
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engines/parallel_test.sh
                   $<TARGET_FILE:foresight_cli> ${PROJECT_SOURCE_DIR})
  add_test(NAME Engines.SlurmArrayGivesTheSerialRunsBits
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engines/slurm_test.sh
                   $<TARGET_FILE:foresight_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Engines.GnuParallelGivesTheSerialRunsBits Engines.SlurmArrayGivesTheSerialRunsBits
    PROPERTIES ENVIRONMENT "FORESIGHT_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
  set_tests_properties(Engines.SlurmArrayGivesTheSerialRunsBits PROPERTIES SKIP_RETURN_CODE 77)
  # Mostly waiting (on Slurm, on processes): started first, they overlap the rest of the suite.
  set_tests_properties(Engines.GnuParallelGivesTheSerialRunsBits Engines.SlurmArrayGivesTheSerialRunsBits
    PROPERTIES COST 1000)
endif()

# The live page (detect --follow --serve, tests/live): the server's refusals, and the page in
# headless Chromium showing what the run's records say. Debian's Python runs it, where Debian's
# python3-selenium is (with chromium and chromium-driver, from scripts/setup).
if(EXISTS /usr/bin/python3)
  set(FORESIGHT_DEBIAN_PYTHON /usr/bin/python3)
else()
  set(FORESIGHT_DEBIAN_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME Live.ThePageShowsWhatTheRecordsSayAndTheServerRefusesTheRest
         COMMAND ${FORESIGHT_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider -rs
                 ${CMAKE_CURRENT_SOURCE_DIR}/live)
set_tests_properties(Live.ThePageShowsWhatTheRecordsSayAndTheServerRefusesTheRest PROPERTIES
  ENVIRONMENT "FORESIGHT_CLI=$<TARGET_FILE:foresight_cli>;FORESIGHT_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared;FORESIGHT_BUILD_DIR=${CMAKE_BINARY_DIR};FORESIGHT_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache"
  TIMEOUT 120)
