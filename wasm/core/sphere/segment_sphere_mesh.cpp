#include "sphere/segment_sphere_mesh.h"

#include <unordered_map>

#include "common/error.h"

namespace sm {

SegmentSphere buildSegmentSphereMesh(const Segmentation& seg, int s, const std::vector<int>& representativeSource) {
  using VR = SegmentSphere::VertexRole;
  using TR = SegmentSphere::TriangleRole;
  const Segment& segment = seg.segments[s];
  SegmentSphere sph;
  sph.segment = s;
  sph.joint = segment.joint;
  std::unordered_map<int, int> local;
  auto localOf = [&](int v) {
    auto [it, inserted] = local.emplace(v, static_cast<int>(sph.vertexSource.size()));
    if (inserted) {
      sph.vertexSource.push_back(v);
      sph.vertexRole.push_back(VR::Own);
      sph.position.push_back(seg.mesh.positions[v]);
    }
    return it->second;
  };
  for (int t = 0; t < seg.mesh.triangleCount(); ++t) {
    if (seg.triangleSegment[t] != s) continue;
    const auto& tri = seg.mesh.triangles[t];
    sph.triangles.push_back({localOf(tri[0]), localOf(tri[1]), localOf(tri[2])});
    sph.triangleRole.push_back(TR::Own);
    sph.triangleSource.push_back(t);
  }
  std::size_t b = 0;
  if (segment.parent >= 0) {
    SM_ASSERT(!segment.boundaries.empty(), "non-root segment without a parent loop");
    const BoundaryLoop& loop = segment.boundaries[0];
    for (int v : loop.vertices) {
      const int l = localOf(v);
      sph.parentLoop.push_back(l);
      sph.vertexRole[l] = VR::ParentBoundary;
    }
    // Cap: closes the parent side; the segment is on the loop's left, the cap on its right.
    Vec3 centroid = Vec3::Zero();
    for (int l : sph.parentLoop) centroid += sph.position[l];
    centroid /= static_cast<double>(sph.parentLoop.size());
    sph.cap = static_cast<int>(sph.vertexSource.size());
    sph.vertexSource.push_back(-1);
    sph.vertexRole.push_back(VR::Cap);
    sph.position.push_back(centroid);
    const int n = static_cast<int>(sph.parentLoop.size());
    for (int i = 0; i < n; ++i) {
      sph.triangles.push_back({sph.parentLoop[(i + 1) % n], sph.parentLoop[i], sph.cap});
      sph.triangleRole.push_back(TR::Cap);
      sph.triangleSource.push_back(-1);
    }
    b = 1;
  }
  SM_ASSERT(segment.boundaries.size() == b + segment.children.size(), "one loop per child");
  for (std::size_t c = 0; c < segment.children.size(); ++c, ++b) {
    const BoundaryLoop& loop = segment.boundaries[b];
    const int child = segment.children[c];
    SM_ASSERT(loop.otherSegment == child, "child loops follow Segment::children");
    SegmentSphere::Shield shield;
    shield.child = child;
    const int rvSource = representativeSource[child];
    SM_ASSERT(rvSource >= 0, "child parameterized before its parent");
    shield.representative = static_cast<int>(sph.vertexSource.size());
    sph.vertexSource.push_back(rvSource);
    sph.vertexRole.push_back(VR::ChildRepresentative);
    sph.position.push_back(seg.mesh.positions[rvSource]);
    for (int v : loop.vertices) {
      SM_ASSERT(local.count(v), "child loop vertex is not on the segment");
      shield.loop.push_back(local.at(v));
    }
    // The segment is on the loop's left; the shield on its right.
    const int n = static_cast<int>(shield.loop.size());
    for (int i = 0; i < n; ++i) {
      sph.triangles.push_back({shield.loop[(i + 1) % n], shield.loop[i], shield.representative});
      sph.triangleRole.push_back(TR::Shield);
      sph.triangleSource.push_back(child);
    }
    sph.shields.push_back(std::move(shield));
  }
  sph.sphere.assign(sph.vertexSource.size(), Vec3::Zero());
  return sph;
}

SegmentSphere buildWholeSphereMesh(const Mesh& mesh, int rootJoint) {
  SegmentSphere sph;
  sph.segment = 0;
  sph.joint = rootJoint;
  const int V = mesh.vertexCount();
  sph.vertexSource.resize(V);
  for (int v = 0; v < V; ++v) sph.vertexSource[v] = v;
  sph.vertexRole.assign(V, SegmentSphere::VertexRole::Own);
  sph.position = mesh.positions;
  sph.triangles = mesh.triangles;
  sph.triangleRole.assign(mesh.triangles.size(), SegmentSphere::TriangleRole::Own);
  sph.triangleSource.resize(mesh.triangles.size());
  for (int t = 0; t < mesh.triangleCount(); ++t) sph.triangleSource[t] = t;
  sph.sphere.assign(V, Vec3::Zero());
  return sph;
}

}  // namespace sm
