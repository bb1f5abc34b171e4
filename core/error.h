// Error types shared by every layer, and the always-on invariant check.
#pragma once

#include <stdexcept>
#include <string>

namespace pb {

// Bad input at a boundary: a config key or value, a file, a preset. Reported
// to the user with exit code 2; the message names the file, key and value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A violated internal invariant: a bug in prunebench, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void FailCheck(const char* condition, const char* file, int line,
                            const std::string& message);

}  // namespace pb

// Always-on invariant check (not compiled out in Release).
#define PB_CHECK(cond, msg)                                   \
  do {                                                        \
    if (!(cond)) ::pb::FailCheck(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
