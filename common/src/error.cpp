#include "omnipitch/common/error.hpp"

namespace omnipitch {

void failInvariant(const char* condition, const char* file, int line) {
  throw InternalError(std::string("invariant '") + condition + "' broken at " + file + ":" +
                      std::to_string(line));
}

}  // namespace omnipitch
