#include "segment/segment_json.h"

#include <cmath>

#include "segment/segment_metrics.h"

namespace sm {

nlohmann::json segmentationToJson(const Segmentation& seg, const Skeleton& skeleton) {
  using nlohmann::json;
  static const char* kType[] = {"bag", "tube", "vest"};
  json segments = json::array();
  for (const Segment& g : seg.segments) {
    json boundaries = json::array();
    for (const BoundaryLoop& b : g.boundaries)
      boundaries.push_back({{"to_joint", skeleton.jointName(seg.segments[b.otherSegment].joint)},
                            {"vertices", b.vertices.size()},
                            {"length", b.length},
                            {"balance", loopBalance(seg, b)},
                            {"zigzag", loopZigzag(b.vertices, seg.mesh.positions)}});
    json contracted = json::array();
    for (int j : g.contractedJoints) contracted.push_back(skeleton.jointName(j));
    segments.push_back({{"joint", skeleton.jointName(g.joint)},
                        {"parent_joint", g.parent >= 0 ? json(skeleton.jointName(seg.segments[g.parent].joint)) : json(nullptr)},
                        {"triangles", g.triangles},
                        {"type", kType[g.type]},
                        {"contracted", contracted},
                        {"boundaries", boundaries}});
  }
  json reparented = json::array();
  for (const Reparenting& r : seg.reparented)
    reparented.push_back({{"joint", skeleton.jointName(r.joint)},
                          {"skeleton_parent", r.skeletonParent >= 0 ? json(skeleton.jointName(r.skeletonParent)) : json(nullptr)},
                          {"new_parent", skeleton.jointName(r.newParent)},
                          {"reason", r.reason}});
  return {{"segments", segments},
          {"reparented", reparented},
          {"tree_valid", seg.treeValid},
          {"boundary_balance", seg.boundaryBalance},
          {"boundary_balance_naive", seg.boundaryBalanceNaive},
          {"zigzag", seg.zigzag},
          {"seconds", seg.seconds},
          {"vertices", seg.mesh.vertexCount()},
          {"triangles", seg.mesh.triangleCount()},
          {"notes", seg.notes}};
}

Character segmentationPreview(const Character& character, const Segmentation& seg) {
  Character c = character.copy();
  c.mesh = seg.mesh;
  c.skin = seg.skin;
  c.mesh.cornerColors.resize(3 * static_cast<std::size_t>(c.mesh.triangleCount()));
  for (int t = 0; t < c.mesh.triangleCount(); ++t) {
    const double h = std::fmod(seg.triangleSegment[t] * 0.61803398875, 1.0) * 6.0;
    const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
    const int i = static_cast<int>(h);
    const double r[] = {1, x, 0, 0, x, 1}, g[] = {x, 1, 1, x, 0, 0}, b[] = {0, 0, x, 1, 1, x};
    const Vec4f col(0.15f + 0.85f * float(r[i]), 0.15f + 0.85f * float(g[i]), 0.15f + 0.85f * float(b[i]), 1.0f);
    for (int k = 0; k < 3; ++k) c.mesh.cornerColors[3 * t + k] = col;
  }
  return c;
}

}  // namespace sm
