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

# The sanitizer build, shared by the test suite and the fuzzers: clang with AddressSanitizer and
# UBSan, libFuzzer's coverage in every object, line tables only (-g1) for the stack traces.
configure_sanitized() {
  CXX=clang++ CC=clang configure build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFORESIGHT_BUILD_FUZZ=ON -DFORESIGHT_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
}
