# libFuzzer targets, one per parser. Configure with clang and -DFORESIGHT_BUILD_FUZZ=ON
# (scripts/fuzz does it); every target also runs under AddressSanitizer and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORESIGHT_BUILD_FUZZ needs clang (CXX=clang++)")
endif()
file(GLOB FORESIGHT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(fuzzers)  # all of them: scripts/fuzz builds this and the library only
foreach(src ${FORESIGHT_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(fuzzers ${name})
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE foresight::foresight ${FORESIGHT_INTERNAL_DEPENDENCIES})
endforeach()
