# The fuzz targets, one per parser, each a LLVMFuzzerTestOneInput under AddressSanitizer and
# UBSan. With -DFORESIGHT_BUILD_FUZZ=ON (clang; scripts/fuzz) they are libFuzzer programs that
# explore; in a sanitizer build without it (scripts/test) each is linked with replay_main.cpp
# instead and runs its seed corpus once, a regression test without libFuzzer's instrumentation.
file(GLOB FORESIGHT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(fuzzers)  # all of them: scripts/fuzz builds this and the library only
foreach(src ${FORESIGHT_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(fuzzers ${name})
  if(FORESIGHT_BUILD_FUZZ)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  endif()
  target_link_libraries(${name} PRIVATE foresight_internal)
endforeach()
