# Sourced by scripts/setup, scripts/test and scripts/fuzz: configures a build directory with
# Ninja (CMake's Makefiles keep a core idle through much of a fresh build here).
# configure DIR [cmake arguments...]
configure() {
  local dir=$1
  shift
  # A directory configured by an older checkout with another generator is configured afresh
  # (CMake refuses to switch generators in place); the objects are rebuilt either way.
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  local launcher=()  # ccache, when the machine has it
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -G Ninja -S . -B "$dir" "${launcher[@]}" "$@" >/dev/null
}

# The sanitizer build of the test suite (scripts/test): clang with AddressSanitizer and UBSan,
# line tables only (-g1) for the stack traces; its fuzz targets replay their seeds.
configure_sanitized() {
  CXX=clang++ CC=clang configure build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFORESIGHT_SANITIZE=ON -DFORESIGHT_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
}

# The fuzzing build (scripts/fuzz): the same, with libFuzzer's coverage in every object, and
# only the library and the fuzz targets.
configure_fuzzing() {
  CXX=clang++ CC=clang configure build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFORESIGHT_BUILD_FUZZ=ON -DFORESIGHT_BUILD_TESTS=OFF -DFORESIGHT_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
}
