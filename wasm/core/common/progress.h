// Progress reporting for long work: a stage name and a fraction in [0, 1].
#pragma once

#include <functional>
#include <string_view>

namespace sm {

/// Called by long-running functions; may be empty. Must be cheap: callers report at most a few
/// hundred times per stage.
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

inline void report(const ProgressFn& progress, std::string_view stage, double fraction) {
  if (progress) progress(stage, fraction);
}

}  // namespace sm
