// Fuzz target: the fault text of --fault (foresight/control/fault.hpp). Bad text is refused
// with InputError; good text gives faults whose text form reads back to the same faults.
#include <cstdlib>
#include <string>

#include "control/fault_runtime.hpp"
#include "foresight/control/fault.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const foresight::Faults faults = foresight::parse_faults(text);
    const foresight::FaultSchedule schedule(faults);  // valid faults make a schedule
    if (!(foresight::parse_faults(foresight::format_faults(faults)).list == faults.list))
      std::abort();  // the text form does not read back
  } catch (const foresight::InputError&) {
  }
  return 0;
}
