#include "sphere/sphere_locator.h"

#include <utility>

#include "common/error.h"
#include "mesh/predicates.h"
#include "segment/dual_graph.h"
#include "sphere/spherical_geometry.h"

namespace sm {

SphereLocator::SphereLocator(const SegmentSphere& s, std::vector<Vec3> surface, const std::string& what)
    : s_(s), next_(triangleNeighbors(s.triangles)), surface_(std::move(surface)) {
  if (surface_.size() != s.sphere.size()) throw InvariantError(what + ": one surface point per sphere vertex expected");
  for (const auto& across : next_)
    for (int g : across)
      if (g < 0) throw InvariantError(what + " is not closed");
}

int SphereLocator::locate(const Vec3& p, int from) const {
  int f = from < 0 ? 0 : from;
  unsigned turn = 0;
  for (std::size_t step = 0; step < 4 * s_.triangles.size() + 16; ++step) {
    bool moved = false;
    for (int i = 0; i < 3 && !moved; ++i) {
      const int k = int((i + turn) % 3);
      if (orientSphere(s_.sphere[s_.triangles[f][k]], s_.sphere[s_.triangles[f][(k + 1) % 3]], p) < 0) {
        f = next_[f][k];
        moved = true;
      }
    }
    if (!moved) return f;
    ++turn;
  }
  for (std::size_t g = 0; g < s_.triangles.size(); ++g) {
    const auto& [i, j, k] = s_.triangles[g];
    if (orientSphere(s_.sphere[i], s_.sphere[j], p) >= 0 && orientSphere(s_.sphere[j], s_.sphere[k], p) >= 0 &&
        orientSphere(s_.sphere[k], s_.sphere[i], p) >= 0)
      return static_cast<int>(g);
  }
  return -1;
}

Vec3 SphereLocator::point(int f, const Vec3& p) const {
  const auto& [i, j, k] = s_.triangles[f];
  const Vec3 w = sphereBarycentric(p, s_.sphere[i], s_.sphere[j], s_.sphere[k]);
  return w.x() * surface_[i] + w.y() * surface_[j] + w.z() * surface_[k];
}

}  // namespace sm
