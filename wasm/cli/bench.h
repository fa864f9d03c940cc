// `spheremorph bench [STAGE] [FILE...]`: timings of the core's stages on fixed inputs.
#pragma once

#include <string>
#include <vector>

namespace smcli {

/// Prints one line per input and stage: seconds (best of `repeats`) and triangles per second.
/// Stages: load (parse + weld + topology), generate (the built-ins), segment (stage 1), param
/// (stage 2, hierarchical "param" and single-sphere "param-1", one run each). With no FILE, the
/// inputs are the built-ins and every .glb in ../shared/characters (when present).
int bench(const std::vector<std::string>& args);

}  // namespace smcli
