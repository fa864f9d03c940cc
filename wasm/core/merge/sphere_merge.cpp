#include "merge/sphere_merge.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "common/error.h"
#include "sphere/distortion_relax.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/sphere_metrics.h"

namespace sm {
namespace {

using VR = SegmentSphere::VertexRole;
using TR = SegmentSphere::TriangleRole;

// Merges segment c (its stage-2 sphere `child`) into `m` at c's shield.
// `seams` grows by the shield's loop: where the child's region meets the parent's.
void mergeChild(MergedSphere& m, const SegmentSphere& child, int c, const EmbedOptions& options,
                std::vector<int>& seams) {
  SegmentSphere& s = m.sphere;
  const auto at = std::find_if(s.shields.begin(), s.shields.end(), [&](const auto& sh) { return sh.child == c; });
  SM_ASSERT(at != s.shields.end(), "a merged segment has a shield in its parent");
  const SegmentSphere::Shield shield = *at;
  s.shields.erase(at);
  const std::string what = "merging segment " + std::to_string(c) + " into segment " + std::to_string(s.segment);
  if (child.parentLoop.size() != shield.loop.size())
    throw InvariantError(what + ": the child's parent loop and the shield differ in length");
  if (shield.representative < 0 || child.representative < 0)
    throw InvariantError(what + ": no representative vertex");

  // The child's vertices in the merged sphere: its parent loop is the shield's loop, its
  // representative the shield's apex, its cap is dropped (it stands for the parent), the rest new.
  std::unordered_map<int, int> loopBySource;
  for (int l : shield.loop) loopBySource.emplace(s.vertexSource[l], l);
  const int V0 = static_cast<int>(s.vertexSource.size());
  std::vector<int> map(child.vertexSource.size(), -1);
  for (int v = 0; v < static_cast<int>(child.vertexSource.size()); ++v) {
    const VR role = child.vertexRole[v];
    if (role == VR::Cap) continue;
    if (role == VR::ParentBoundary) {
      const auto it = loopBySource.find(child.vertexSource[v]);
      if (it == loopBySource.end()) throw InvariantError(what + ": a parent-loop vertex is not on the shield's loop");
      map[v] = it->second;
    } else if (v == child.representative) {
      map[v] = shield.representative;
    } else {
      map[v] = static_cast<int>(s.vertexSource.size());
      s.vertexSource.push_back(child.vertexSource[v]);
      s.vertexRole.push_back(role);
      s.position.push_back(child.position[v]);
      s.sphere.push_back(Vec3::Zero());
      m.vertexSegment.push_back(c);
    }
  }
  m.vertexSegment[shield.representative] = c;
  for (const auto& g : child.shields) m.vertexSegment[map[g.representative]] = g.child;

  // The joined mesh: the parent's triangles but the shield fan, then the child's but its cap.
  std::vector<std::array<int, 3>> triangles;
  std::vector<TR> roles;
  std::vector<int> sources;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangleRole[t] == TR::Shield && s.triangleSource[t] == c) continue;
    triangles.push_back(s.triangles[t]);
    roles.push_back(s.triangleRole[t]);
    sources.push_back(s.triangleSource[t]);
  }
  const int parentTriangles = static_cast<int>(triangles.size());
  for (std::size_t t = 0; t < child.triangles.size(); ++t) {
    if (child.triangleRole[t] == TR::Cap) continue;
    const auto& tri = child.triangles[t];
    triangles.push_back({map[tri[0]], map[tri[1]], map[tri[2]]});
    roles.push_back(child.triangleRole[t]);
    sources.push_back(child.triangleSource[t]);
  }
  for (const auto& g : child.shields) {
    SegmentSphere::Shield moved{g.child, map[g.representative], {}};
    for (int l : g.loop) moved.loop.push_back(map[l]);
    s.shields.push_back(std::move(moved));
  }
  s.vertexRole[shield.representative] = VR::Own;  // the child's representative vertex itself

  // For the embedding, the parent's vertices are fixed and its triangles do not count.
  const std::vector<VR> vertexRoles = s.vertexRole;
  for (int v = 0; v < V0; ++v) s.vertexRole[v] = VR::ParentBoundary;
  s.triangles = triangles;
  s.triangleRole = roles;
  for (int t = 0; t < parentTriangles; ++t) s.triangleRole[t] = TR::Cap;
  s.triangleSource = sources;

  ProgressiveMesh mesh(static_cast<int>(s.vertexSource.size()), triangles);
  const auto problems = mesh.validate();
  if (!problems.empty()) throw InvariantError(what + ": the joined mesh is invalid: " + problems.front());
  for (const CollapseRecord& r : child.collapses) {
    const int from = map[r.from], to = map[r.to];
    if (from < 0 || to < 0 || !mesh.isCollapseOk(from, to))
      throw InvariantError(what + ": a collapse of the child breaks the link condition on the joined mesh");
    mesh.collapse(from, to);
  }
  // What is left of the child is its base shape, the shield fan: its vertices are where the
  // parent's embedding put them.
  embedProgressively(s, mesh, options);
  SM_ASSERT(mesh.triangles() == triangles, "merging restores the joined mesh");
  s.vertexRole = vertexRoles;
  s.triangleRole = roles;
  requireBijective(s, nullptr, "after " + what);
  m.mergedSegments.push_back(c);
  seams.insert(seams.end(), shield.loop.begin(), shield.loop.end());
}

}  // namespace

EmbedOptions mergeEmbedOptions() {
  EmbedOptions e;
  e.relax.solver = DistortionRelaxOptions::Solver::VertexNewton;
  return e;
}

DistortionRelaxOptions mergedSphereRelax() {
  DistortionRelaxOptions r = EmbedOptions{}.relax;
  r.solver = DistortionRelaxOptions::Solver::GlobalNewton;
  r.maxSweeps = EmbedOptions{}.finalRelaxSweeps;
  return r;
}

std::vector<MergedSphere> mergeSpheres(const SphereParameterization& p, const std::vector<uint8_t>& major,
                                       const EmbedOptions& options, const DistortionRelaxOptions& mergedRelax) {
  const int S = static_cast<int>(p.spheres.size());
  if (static_cast<int>(major.size()) != S) throw InputError("sphere merging: one major flag per segment is needed");
  std::vector<MergedSphere> out;
  for (int s = 0; s < S; ++s) {
    const SegmentSphere& sphere = p.spheres[s];
    if (sphere.parentLoop.empty() && !major[s])
      throw InputError("sphere merging: the root segment's joint must be a major joint");
    if (!major[s]) continue;
    MergedSphere m;
    m.sphere = sphere;
    m.vertexSegment.assign(sphere.vertexSource.size(), s);
    if (sphere.cap >= 0) m.vertexSegment[sphere.cap] = -1;
    for (const auto& sh : sphere.shields) m.vertexSegment[sh.representative] = sh.child;
    std::vector<int> seams;
    for (bool again = true; again;) {
      again = false;
      for (const auto& sh : m.sphere.shields)
        if (!major[sh.child]) {
          const int c = sh.child;
          mergeChild(m, p.spheres[c], c, options, seams);
          again = true;
          break;
        }
    }
    if (!m.mergedSegments.empty() && mergedRelax.maxSweeps > 0) {
      // Every region where stage 2 put it: the loops between merged segments are held.
      std::vector<uint8_t> held(m.sphere.sphere.size(), 0);
      for (int v : seams) held[v] = 1;
      relaxDistortion(m.sphere, ProgressiveMesh(static_cast<int>(m.sphere.sphere.size()), m.sphere.triangles), mergedRelax,
                      held);
      requireBijective(m.sphere, nullptr, "after relaxing the merged sphere of segment " + std::to_string(s));
    }
    m.sphere.figures = SphereFigures{};
    measureSphere(m.sphere);
    m.inverted = m.sphere.figures.inverted;
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace sm
