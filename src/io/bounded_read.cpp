// Bounded reads of whole files (see io/bounded_read.hpp).
#include "io/bounded_read.hpp"

#include <fstream>

#include "foresight/core/error.hpp"

namespace foresight {

std::string read_at_most(const std::string& path, std::uintmax_t max_bytes,
                         const std::string& too_big) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(path, "cannot open file");
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= max_bytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError::in_file(path, "cannot read file");
  if (text.size() > max_bytes) throw InputError::in_file(path, too_big);
  return text;
}

}  // namespace foresight
