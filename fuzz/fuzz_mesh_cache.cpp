// Fuzz target: a mesh-cache entry read back (model/mesh_cache.hpp). Each input is tried as the
// entry it is and, when it is long enough, with its checksum made right, so that the reader's
// checks past the checksum are explored too. A damaged entry is a miss: find() must not throw.
#include <cstring>

#include "foresight/core/error.hpp"
#include "fuzz_support.hpp"
#include "model/mesh_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cache = foresight::mesh_cache;
  const std::string key = "0123456789abcdef0123456789abcdef-42";
  std::string entry(reinterpret_cast<const char*>(data), size);
  constexpr std::size_t kHeader = 32;  // magic, vertex and triangle counts, checksum
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      if (entry.size() < kHeader) break;
      const std::uint64_t sum = cache::entry_checksum(key, std::string_view(entry).substr(kHeader));
      std::memcpy(entry.data() + 24, &sum, sizeof sum);
    }
    foresight::fuzz::write_input("mesh-" + key + ".bin",
                                 reinterpret_cast<const std::uint8_t*>(entry.data()), entry.size());
    (void)cache::find(foresight::fuzz::scratch_dir(), key, "mesh.obj");
  }
  return 0;
}
