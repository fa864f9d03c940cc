#include "builtin/skin_from_solids.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace sm::builtin {

SkinWeights skinFromSolids(const std::vector<Vec3>& positions,
                           const std::vector<Primitive>& solids, int jointCount,
                           const SolidSkinOptions& options) {
  SM_ASSERT(options.falloff > 0 && options.maxInfluences >= 1, "skinFromSolids: bad options");
  SkinWeights skin;
  std::vector<double> d(jointCount);
  std::vector<std::pair<double, int>> w;
  for (const Vec3& p : positions) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    for (const Primitive& s : solids) d[s.joint] = std::min(d[s.joint], s.distance(p));
    const double dmin = *std::min_element(d.begin(), d.end());
    w.clear();
    for (int j = 0; j < jointCount; ++j)
      if (std::isfinite(d[j])) w.push_back({std::exp(-(d[j] - dmin) / options.falloff), j});
    std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
    if (static_cast<int>(w.size()) > options.maxInfluences) w.resize(options.maxInfluences);
    double sum = 0;
    for (const auto& e : w) sum += e.first;
    int kept = 0;
    for (const auto& e : w)
      if (kept == 0 || e.first / sum >= options.minWeight) ++kept;
    w.resize(kept);
    sum = 0;
    for (const auto& e : w) sum += e.first;
    for (const auto& e : w) {
      skin.joints.push_back(e.second);
      skin.weights.push_back(static_cast<float>(e.first / sum));
    }
    skin.offsets.push_back(static_cast<int>(skin.joints.size()));
  }
  return skin;
}

}  // namespace sm::builtin
