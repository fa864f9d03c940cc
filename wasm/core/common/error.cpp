#include "common/error.h"

namespace sm {

void failInvariant(const char* condition, const char* file, int line, const std::string& detail) {
  std::string message = std::string("internal invariant failed: ") + condition + " at " + file +
                        ":" + std::to_string(line);
  if (!detail.empty()) message += " (" + detail + ")";
  throw InvariantError(message);
}

}  // namespace sm
