#include "foresight/control/fault.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foresight/core/error.hpp"

namespace foresight {

WheelFault parse_fault(const std::string& text) {
  WheelFault fault;
  if (text.empty() || text == "none") return fault;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    const std::string wheel = item.substr(0, eq);
    if (eq == std::string::npos || (wheel != "left" && wheel != "right"))
      throw FieldError("fault", "expected left=SCALE and/or right=SCALE, got '" + item + "'");
    std::size_t used = 0;
    double scale = NAN;
    try {
      scale = std::stod(item.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() - eq - 1 || !(scale >= 0.0 && scale <= 2.0))
      throw FieldError("fault", "scale must be a number in [0, 2], got '" + item + "'");
    (wheel == "left" ? fault.left_scale : fault.right_scale) = scale;
  }
  return fault;
}

}  // namespace foresight
