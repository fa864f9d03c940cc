#include "builtin/builtin.h"

namespace sm {

const std::vector<BuiltinInfo>& builtinCharacters() {
  static const std::vector<BuiltinInfo> list = {
      {"biped", "Biped", &makeBiped},
      {"quadruped", "Quadruped", &makeQuadruped},
      {"hexapod", "Hexapod", &makeHexapod},
  };
  return list;
}

}  // namespace sm
