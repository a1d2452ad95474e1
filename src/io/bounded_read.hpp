#pragma once
// Reading a whole untrusted file with a bound on its size, as the readers of URDFs and figure
// data do: a hostile or damaged file is refused with one line rather than exhausting memory.
#include <cstdint>
#include <string>

namespace foresight {

/// The bytes of `path`, read in chunks and stopping one chunk past `max_bytes` (the file may
/// grow while it is read). Throws InputError naming the file: `cannot open file`, `cannot read
/// file`, or `too_big` when it holds more than max_bytes.
std::string read_at_most(const std::string& path, std::uintmax_t max_bytes,
                         const std::string& too_big);

}  // namespace foresight
