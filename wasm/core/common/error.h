// Errors and internal checks shared by every stage.
//
// Two kinds of checks (see STYLE.md):
//  - input checks at public entry points throw sm::InputError whose message names the problem
//    and the place ("accessor 3 (POSITION of mesh 'Body' primitive 0): vertex 17 is NaN");
//  - internal invariants use SM_ASSERT, which reports file and line. It is active unless
//    SPHEREMORPH_NO_ASSERT is defined, so tests always keep it.
#pragma once

#include <stdexcept>
#include <string>

namespace sm {

/// Bad input: the message says what is wrong and where. Callers (CLI, bindings) print it as
/// "error: <message>".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A broken internal invariant: a bug in SphereMorph, never the user's fault.
class InvariantError : public std::logic_error {
 public:
  explicit InvariantError(const std::string& message) : std::logic_error(message) {}
};

[[noreturn]] void failInvariant(const char* condition, const char* file, int line,
                                const std::string& detail);

}  // namespace sm

#ifdef SPHEREMORPH_NO_ASSERT
#define SM_ASSERT(cond, detail) ((void)0)
#else
#define SM_ASSERT(cond, detail)                                      \
  do {                                                               \
    if (!(cond)) ::sm::failInvariant(#cond, __FILE__, __LINE__, (detail)); \
  } while (0)
#endif
