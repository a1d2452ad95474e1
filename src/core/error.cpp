#include "foresight/core/error.hpp"

#include <sstream>

namespace foresight {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace foresight
