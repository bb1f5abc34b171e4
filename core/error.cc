#include "core/error.h"

namespace pb {

void FailCheck(const char* condition, const char* file, int line,
               const std::string& message) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) +
                      ": check failed: " + condition +
                      (message.empty() ? "" : " (" + message + ")"));
}

}  // namespace pb
