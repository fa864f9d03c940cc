#include "segment/segment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "common/error.h"
#include "common/stopwatch.h"
#include "mesh/topology.h"
#include "segment/boundary_loops.h"
#include "segment/compliance.h"
#include "segment/cut_band.h"
#include "segment/fuzzy_clustering.h"
#include "segment/fuzzy_min_cut.h"
#include "segment/level_set_cut.h"
#include "segment/region_disk.h"
#include "segment/relabel.h"
#include "segment/segment_metrics.h"
#include "segment/segment_tree.h"

namespace sm {

void SegmentOptions::validate() const {
  auto bad = [](const std::string& what) { throw InputError("segment options: " + what); };
  if (!(dualGraph.geodesicShare >= 0 && dualGraph.geodesicShare <= 1)) bad("dualGraph.geodesicShare must be in [0, 1]");
  if (!(dualGraph.convexEta > 0 && dualGraph.convexEta <= 1)) bad("dualGraph.convexEta must be in (0, 1]");
  if (smoothing.iterations < 0 || smoothing.iterations > 1000) bad("smoothing.iterations must be in [0, 1000]");
  if (!(smoothing.step > 0 && smoothing.step <= 1)) bad("smoothing.step must be in (0, 1]");
  if (!(smoothing.crease >= 0 && std::isfinite(smoothing.crease))) bad("smoothing.crease must be >= 0");
  if (!(smoothing.snap >= 0 && smoothing.snap < 1)) bad("smoothing.snap must be in [0, 1)");
  if (!(fuzzyRadius >= 0 && std::isfinite(fuzzyRadius))) bad("fuzzyRadius must be >= 0");
  if (!(perturbation > 0 && perturbation < 0.1)) bad("perturbation must be in (0, 0.1)");
  if (!(crossingSnap >= 0 && crossingSnap < 0.5)) bad("crossingSnap must be in [0, 0.5)");
  if (minTriangles < 1) bad("minTriangles must be >= 1");
  if (!(keepShare >= 0 && keepShare <= 1)) bad("keepShare must be in [0, 1]");
  if (clustering.maxIterations < 0 || clustering.maxIterations > 1000) bad("clustering.maxIterations must be in [0, 1000]");
  if (!(clustering.complianceExponent >= 0 && clustering.complianceExponent <= 16)) bad("clustering.complianceExponent must be in [0, 16]");
  if (!(clustering.distanceOffset > 0 && std::isfinite(clustering.distanceOffset))) bad("clustering.distanceOffset must be > 0");
  if (clustering.candidates < 1 || clustering.candidates > 1000) bad("clustering.candidates must be in [1, 1000]");
  if (!(cut.epsilon >= 0 && cut.epsilon <= 1)) bad("cut.epsilon must be in [0, 1]");
  if (!(cut.crease >= 0 && std::isfinite(cut.crease))) bad("cut.crease must be >= 0");
  if (!(cut.crossingFloor > 0 && std::isfinite(cut.crossingFloor))) bad("cut.crossingFloor must be > 0");
  if (!(cut.crossingRadius >= 0 && std::isfinite(cut.crossingRadius))) bad("cut.crossingRadius must be >= 0");
  if (bandRings < 0 || bandRings > 100) bad("bandRings must be in [0, 100]");
  if (!(bandFloor > 0 && bandFloor < 1)) bad("bandFloor must be in (0, 1)");
}

void requireSegmentableSurface(const Character& character) {
  const std::string where = "character '" + character.name + "'";
  const Mesh& m = character.mesh;
  if (m.triangleCount() == 0) throw InputError(where + ": the skinned mesh has no triangles");
  if (static_cast<int>(character.skin.offsets.size()) != m.vertexCount() + 1)
    throw InputError(where + ": the skin weights do not cover every vertex");
  if (character.skeleton.joints.empty()) throw InputError(where + ": the skeleton has no joints");
  for (int v = 0; v < m.vertexCount(); ++v)
    if (character.skin.influenceCount(v) == 0)
      throw InputError(where + ": vertex " + std::to_string(v) + " has no skin weights");
  const TopologyReport topo = analyzeTopology(m.vertexCount(), m.triangles);
  const std::string need = "; segmentation needs one closed, manifold, genus-0 surface";
  if (topo.pieces != 1) {
    int second = -1;
    for (int t = 0; t < m.triangleCount() && second < 0; ++t)
      if (topo.trianglePiece[t] != 0) second = t;
    throw InputError(where + ": the skinned mesh is " + std::to_string(topo.pieces) +
                     " separate pieces, not one (the largest has " + std::to_string(topo.largestPieceTriangles) +
                     " of " + std::to_string(m.triangleCount()) + " triangles; triangle " + std::to_string(second) +
                     " lies on another piece)" + need);
  }
  // An example edge used by other than two triangles, to name the place.
  auto exampleEdge = [&](bool boundary) {
    std::map<std::pair<int, int>, int> uses;
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
    for (auto [e, n] : uses)
      if (boundary ? n == 1 : n > 2) {
        const Vec3& p = m.positions[e.first];
        return "; e.g. the edge between vertices " + std::to_string(e.first) + " and " + std::to_string(e.second) +
               " near (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") has " +
               std::to_string(n) + (n == 1 ? " triangle" : " triangles");
      }
    return std::string();
  };
  if (topo.nonManifoldEdges || topo.nonManifoldVertices || topo.inconsistentEdges)
    throw InputError(where + ": the surface is not manifold (" + std::to_string(topo.nonManifoldEdges) +
                     " non-manifold edges, " + std::to_string(topo.nonManifoldVertices) + " non-manifold vertices, " +
                     std::to_string(topo.inconsistentEdges) + " inconsistently oriented edges" +
                     exampleEdge(false) + ")" + need);
  if (!topo.closed())
    throw InputError(where + ": the surface is not closed (" + std::to_string(topo.boundaryEdges) +
                     " boundary edges in " + std::to_string(topo.holes) + " holes" + exampleEdge(true) + ")" + need);
  if (topo.genus != 0)
    throw InputError(where + ": the surface is not genus 0 (genus " + std::to_string(topo.genus) +
                     ", Euler characteristic " + std::to_string(topo.eulerCharacteristic) + ")" + need);
}

namespace {

struct WorkSegment {
  int joint = -1;
  int parent = -1;
  bool alive = true;
};

bool inSubtree(const std::vector<WorkSegment>& segs, int x, int s) {
  for (int p = x; p >= 0; p = segs[p].parent)
    if (p == s) return true;
  return false;
}

std::vector<int> childrenOf(const std::vector<WorkSegment>& segs, int s) {
  std::vector<int> c;
  for (int i = 0; i < static_cast<int>(segs.size()); ++i)
    if (segs[i].alive && segs[i].parent == s) c.push_back(i);
  return c;
}

// Folds segment c into its parent: joints, triangles, children.
void mergeIntoParent(std::vector<WorkSegment>& segs, std::vector<int>& jointSegment, std::vector<int>& label, int c) {
  const int p = segs[c].parent;
  for (int& s : jointSegment)
    if (s == c) s = p;
  for (int& l : label)
    if (l == c) l = p;
  for (auto& s : segs)
    if (s.alive && s.parent == c) s.parent = p;
  segs[c].alive = false;
}

}  // namespace

Segmentation segmentCharacter(const Character& character, const SegmentOptions& options, const ProgressFn& progress) {
  const Stopwatch watch;
  options.validate();
  requireSegmentableSurface(character);
  const Skeleton& skeleton = character.skeleton;
  const int J = static_cast<int>(skeleton.joints.size());
  report(progress, "segment", 0.0);

  Segmentation seg;
  seg.mesh = character.mesh;
  seg.skin = character.skin;
  Mesh& mesh = seg.mesh;
  if (mesh.triangleMaterial.size() != mesh.triangles.size()) mesh.triangleMaterial.assign(mesh.triangles.size(), 0);

  // 1-3: crisp labelling (k = the joints that own triangles), tree, k-way fuzzy clustering,
  // Alg. 1 / Alg. 2 relabelling of the seeds.
  const bool minCut = options.boundary == SegmentOptions::Boundary::MinCut;
  const std::vector<int> largest = largestComplianceJoints(mesh, seg.skin);
  std::vector<std::array<int, 3>> neighbors = triangleNeighbors(mesh.triangles);
  SegmentTree tree = decideSegmentTree(skeleton, mesh, largest, neighbors, options.keepShare);
  const int S0 = static_cast<int>(tree.joint.size());
  std::vector<int> seed = tree.triangleLabel;
  FuzzyClustering clusters;
  if (minCut) {
    clusters = fuzzyClusterKWay(buildDualGraph(mesh, options.dualGraph),
                                groupCompliance(mesh, seg.skin, tree.jointSegment), S0, options.clustering);
    for (int t = 0; t < mesh.triangleCount(); ++t) seed[t] = clusters.label[t] >= 0 ? clusters.label[t] : 0;
    seg.notes.push_back("fuzzy clustering: k = " + std::to_string(S0) + ", representatives " +
                        (clusters.converged ? "settled after " : "still moving after ") +
                        std::to_string(clusters.iterations) + " re-choices");
  }
  relabelUntilValid(neighbors, tree.parent, seed);

  std::vector<WorkSegment> segs(S0);
  for (int s = 0; s < S0; ++s) segs[s] = {tree.joint[s], tree.parent[s], true};
  std::vector<int> jointSegment = tree.jointSegment;
  std::vector<int> label(mesh.triangleCount(), 0);
  std::vector<int> source(mesh.triangleCount());
  std::iota(source.begin(), source.end(), 0);

  std::vector<int> seedSize(S0, 0);
  for (int l : seed) ++seedSize[l];
  auto orderedChildren = [&](int s) {
    std::vector<int> c = childrenOf(segs, s);
    std::stable_sort(c.begin(), c.end(), [&](int a, int b) { return seedSize[a] > seedSize[b]; });
    return c;
  };

  // 4: top-down cuts.
  int levelSetFallbacks = 0;  // children whose fuzzy region borders only one side
  std::vector<int> queue = orderedChildren(0);
  int done = 0;
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const int c = queue[qi];
    if (!segs[c].alive) continue;
    const int p = segs[c].parent;
    report(progress, "segment", 0.05 + 0.85 * done++ / std::max(1, S0 - 1));
    const int V = mesh.vertexCount();
    std::vector<uint8_t> inSub(J, 0), own(J, 0);
    for (int j = 0; j < J; ++j) {
      inSub[j] = inSubtree(segs, jointSegment[j], c);
      own[j] = jointSegment[j] == p;
    }
    std::vector<double> wc = groupWeight(seg.skin, V, inSub), f(V);
    if (options.cutField == SegmentOptions::CutField::SubtreeSum) {
      const std::vector<double> wp = groupWeight(seg.skin, V, own);
      for (int v = 0; v < V; ++v) f[v] = wc[v] - wp[v];
    } else {
      std::vector<double> w(segs.size(), 0.0);
      std::vector<uint8_t> segInSub(segs.size(), 0);
      for (int s = 0; s < static_cast<int>(segs.size()); ++s) segInSub[s] = segs[s].alive && inSubtree(segs, s, c);
      for (int v = 0; v < V; ++v) {
        for (int i = seg.skin.offsets[v]; i < seg.skin.offsets[v + 1]; ++i) w[jointSegment[seg.skin.joints[i]]] += seg.skin.weights[i];
        double in = 0, out = 0;  // largest segment weight inside / outside c's subtree
        for (int i = seg.skin.offsets[v]; i < seg.skin.offsets[v + 1]; ++i) {
          const int s = jointSegment[seg.skin.joints[i]];
          if (segInSub[s]) in = std::max(in, w[s]);
          else out = std::max(out, w[s]);
        }
        for (int i = seg.skin.offsets[v]; i < seg.skin.offsets[v + 1]; ++i) w[jointSegment[seg.skin.joints[i]]] = 0;
        f[v] = in - out;
      }
    }

    const int F = mesh.triangleCount();
    std::vector<uint8_t> avail(F, 0);
    for (int t = 0; t < F; ++t) avail[t] = label[t] == p;
    // Neighbourhood of the weight crossing, crease-aware smoothing and snapping, then the
    // minimum cut in the fuzzy region and the cut field restricted to a band around it.
    if (minCut || options.smoothing.iterations > 0 || options.smoothing.snap > 0) {
      const DualGraph graph = buildDualGraph(mesh, options.dualGraph);
      std::vector<int> sources;
      for (int t = 0; t < F; ++t) {
        if (!avail[t]) continue;
        const auto& tri = mesh.triangles[t];
        const bool a = f[tri[0]] > 0, b = f[tri[1]] > 0, d = f[tri[2]] > 0;
        if (a != b || a != d) sources.push_back(t);
      }
      const double reach = minCut ? std::max(options.fuzzyRadius, options.cut.crossingRadius) : options.fuzzyRadius;
      const std::vector<double> dist = dualDistances(graph, sources, avail, reach);
      std::vector<uint8_t> active(V, 0);
      for (int t = 0; t < F; ++t)
        if (dist[t] <= options.fuzzyRadius)
          for (int v : mesh.triangles[t]) active[v] = 1;
      smoothFieldAcrossCreases(mesh, graph, f, active, options.smoothing);
      if (options.smoothing.snap > 0)
        snapFieldToCreases(vertexCreaseStrength(mesh, graph), f, active, options.smoothing.snap);
      if (minCut) {
        // q: the probability of c's subtree, from the input triangle each refined one lies in.
        std::vector<uint8_t> clusterIn(S0, 0);
        for (int g = 0; g < S0; ++g) {
          int a = g;
          while (!segs[a].alive) a = segs[a].parent;
          clusterIn[g] = inSubtree(segs, a, c);
        }
        std::vector<double> q(F, 0.0);
        const SparseTriangleValues& P = clusters.probability;
        for (int t = 0; t < F; ++t)
          for (int i = P.offsets[source[t]]; i < P.offsets[source[t] + 1]; ++i)
            if (clusterIn[P.group[i]]) q[t] += P.value[i];
        FuzzyCutInput cin;
        cin.mesh = &mesh;
        cin.graph = &graph;
        cin.available = &avail;
        cin.childProbability = &q;
        cin.field = &f;
        cin.crossingDistance = &dist;
        std::vector<uint8_t> repIn(character.mesh.triangleCount(), 0), core(F, 0);
        for (int g = 0; g < S0; ++g)
          if (clusterIn[g] && clusters.representative[g] >= 0) repIn[clusters.representative[g]] = 1;
        for (int t = 0; t < F; ++t) core[t] = avail[t] && repIn[source[t]];
        cin.childCore = &core;
        const FuzzyCut cut = minCutInFuzzyRegion(cin, options.cut);
        if (cut.solved) f = bandCutField(mesh, cut.childSide, f, options.bandRings, options.bandFloor);
        else ++levelSetFallbacks;
      }
    }
    perturbAwayFromZero(f, options.perturbation);
    snapCrossingsToVertices(mesh, f, options.crossingSnap);
    cutAlongZeroLevel(mesh, seg.skin, f, avail, {&label, &source, &seed});
    neighbors = triangleNeighbors(mesh.triangles);

    const int F2 = mesh.triangleCount();
    DiskInput in;
    in.triangles = &mesh.triangles;
    in.neighbors = &neighbors;
    in.vertexCount = mesh.vertexCount();
    in.available.assign(F2, 0);
    in.candidate.assign(F2, 0);
    in.seedScore.assign(F2, 0.0);
    in.outsideScore.assign(F2, 0.0);
    wc = groupWeight(seg.skin, mesh.vertexCount(), inSub);
    for (int t = 0; t < F2; ++t) {
      const auto& tri = mesh.triangles[t];
      in.available[t] = label[t] == p;
      in.candidate[t] = f[tri[0]] + f[tri[1]] + f[tri[2]] > 0;
      const bool seeded = inSubtree(segs, seed[t], c);
      in.seedScore[t] = (seeded ? 1.0 : 0.0) + 1e-3 * (wc[tri[0]] + wc[tri[1]] + wc[tri[2]]);
      in.outsideScore[t] = seeded ? 0.0 : 1.0;
    }
    const std::vector<uint8_t> disk = extractDisk(in);
    const int count = static_cast<int>(std::count(disk.begin(), disk.end(), 1));
    if (count < options.minTriangles) {
      seg.notes.push_back("joint " + skeleton.jointName(segs[c].joint) + " merged into " +
                          skeleton.jointName(segs[p].joint) + ": its cut gives " + std::to_string(count) +
                          " triangles (a valid region needs " + std::to_string(options.minTriangles) + ")");
      mergeIntoParent(segs, jointSegment, label, c);
      // Its children now hang on p: cut them from p's region.
      for (int g : orderedChildren(p))
        if (std::find(queue.begin(), queue.end(), g) == queue.end()) queue.push_back(g);
      continue;
    }
    for (int t = 0; t < F2; ++t)
      if (disk[t]) label[t] = c;
    for (int g : orderedChildren(c)) queue.push_back(g);
  }

  if (levelSetFallbacks > 0)
    seg.notes.push_back(std::to_string(levelSetFallbacks) +
                        " cuts used the weight crossing alone: their fuzzy region bordered only one side");

  // 5: segments too small after their children were cut out go into their parent (a disk with
  // holes glued to its parent along its one parent loop leaves a sphere with holes).
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> count(segs.size(), 0);
    for (int l : label) ++count[l];
    for (int s = 1; s < static_cast<int>(segs.size()); ++s)
      if (segs[s].alive && count[s] < options.minTriangles) {
        seg.notes.push_back("joint " + skeleton.jointName(segs[s].joint) + " merged into " +
                            skeleton.jointName(segs[segs[s].parent].joint) + ": only " + std::to_string(count[s]) +
                            " triangles remain once its children are cut out");
        mergeIntoParent(segs, jointSegment, label, s);
        changed = true;
        break;
      }
    if (!changed && count[0] < options.minTriangles) {
      int biggest = -1;
      for (int s : childrenOf(segs, 0))
        if (biggest < 0 || count[s] > count[biggest]) biggest = s;
      if (biggest >= 0) {
        seg.notes.push_back("joint " + skeleton.jointName(segs[biggest].joint) + " merged into the root " +
                            skeleton.jointName(segs[0].joint) + ": the root keeps only " + std::to_string(count[0]) +
                            " triangles");
        mergeIntoParent(segs, jointSegment, label, biggest);
        changed = true;
      }
    }
  }

  // Compact: root first, then breadth first.
  std::vector<int> order{0}, newIndex(segs.size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (int c : childrenOf(segs, order[i])) order.push_back(c);
  for (std::size_t i = 0; i < order.size(); ++i) newIndex[order[i]] = static_cast<int>(i);
  seg.segments.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const WorkSegment& w = segs[order[i]];
    seg.segments[i].joint = w.joint;
    seg.segments[i].parent = w.parent >= 0 ? newIndex[w.parent] : -1;
  }
  for (std::size_t i = 1; i < order.size(); ++i) seg.segments[seg.segments[i].parent].children.push_back(static_cast<int>(i));
  seg.jointSegment.resize(J);
  for (int j = 0; j < J; ++j) {
    seg.jointSegment[j] = newIndex[jointSegment[j]];
    SM_ASSERT(seg.jointSegment[j] >= 0, "every joint counts towards a live segment");
    if (j != seg.segments[seg.jointSegment[j]].joint) seg.segments[seg.jointSegment[j]].contractedJoints.push_back(j);
  }
  seg.triangleSegment.resize(label.size());
  for (std::size_t t = 0; t < label.size(); ++t) seg.triangleSegment[t] = newIndex[label[t]];
  seg.sourceTriangle = std::move(source);
  for (int s : seg.triangleSegment) ++seg.segments[s].triangles;

  // Loops: parent first, then children in order.
  for (int s = 0; s < static_cast<int>(seg.segments.size()); ++s) {
    Segment& g = seg.segments[s];
    std::vector<BoundaryLoop> loops = boundaryLoopsOf(s, mesh.triangles, neighbors, seg.triangleSegment, mesh.positions);
    auto take = [&](int other) {
      for (BoundaryLoop& l : loops)
        if (l.otherSegment == other && !l.vertices.empty()) {
          g.boundaries.push_back(std::move(l));
          l.vertices.clear();
          return;
        }
    };
    if (g.parent >= 0) take(g.parent);
    for (int c : g.children) take(c);
    const int b = static_cast<int>(g.boundaries.size());
    g.type = b <= 1 ? Segment::Bag : b == 2 ? Segment::Tube : Segment::Vest;
  }

  // Re-parentings that survived the merges, with the final parents.
  for (const Reparenting& r : tree.reparented) {
    const int s = seg.jointSegment[r.joint];
    if (seg.segments[s].joint != r.joint || seg.segments[s].parent < 0) continue;
    Reparenting f = r;
    f.newParent = seg.segments[seg.segments[s].parent].joint;
    if (r.skeletonParent >= 0 && seg.jointSegment[r.skeletonParent] == seg.segments[s].parent) continue;
    seg.reparented.push_back(f);
  }

  report(progress, "segment", 0.95);
  const std::vector<std::string> problems = checkSegmentation(seg, skeleton);
  if (!problems.empty()) {
    std::string all = "segmentation of '" + character.name + "' is invalid:";
    for (const std::string& p : problems) all += "\n  " + p;
    throw InvariantError(all);
  }
  seg.treeValid = true;
  seg.boundaryBalance = boundaryBalance(seg);
  seg.boundaryBalanceNaive = naiveBoundaryBalance(character.mesh, character.skin);
  seg.zigzag = medianZigzag(seg);
  seg.seconds = watch.seconds();
  report(progress, "segment", 1.0);
  return seg;
}

std::vector<std::string> checkSegmentation(const Segmentation& seg, const Skeleton& skeleton) {
  std::vector<std::string> out;
  const Mesh& mesh = seg.mesh;
  const int F = mesh.triangleCount();
  const int S = static_cast<int>(seg.segments.size());
  auto name = [&](int s) {
    const int j = seg.segments[s].joint;
    return "segment " + std::to_string(s) + " (" + (j >= 0 && j < static_cast<int>(skeleton.joints.size()) ? skeleton.jointName(j) : "?") + ")";
  };
  if (S == 0) return {"there are no segments"};
  if (static_cast<int>(seg.triangleSegment.size()) != F) return {"triangleSegment does not have one entry per triangle"};
  if (static_cast<int>(seg.sourceTriangle.size()) != F) out.push_back("sourceTriangle does not have one entry per triangle");
  for (int t = 0; t < F; ++t)
    if (seg.triangleSegment[t] < 0 || seg.triangleSegment[t] >= S) return {"triangle " + std::to_string(t) + " is not labelled"};
  // Tree.
  if (seg.segments[0].parent != -1) out.push_back("segment 0 is not the root");
  std::set<int> joints;
  for (int s = 0; s < S; ++s) {
    const Segment& g = seg.segments[s];
    if (g.joint < 0 || g.joint >= static_cast<int>(skeleton.joints.size()) || !joints.insert(g.joint).second)
      out.push_back(name(s) + " has an invalid or repeated joint");
    if (s > 0 && (g.parent < 0 || g.parent >= S)) {
      out.push_back(name(s) + " has no valid parent");
      return out;
    }
    int steps = 0;
    for (int p = g.parent; p >= 0 && steps <= S; p = seg.segments[p].parent) ++steps;
    if (steps > S) {
      out.push_back(name(s) + " lies on a cycle of parents");
      return out;
    }
    for (int c : g.children)
      if (c < 0 || c >= S || seg.segments[c].parent != s) out.push_back(name(s) + " lists a child that is not its child");
    if (s > 0 && std::count(seg.segments[g.parent].children.begin(), seg.segments[g.parent].children.end(), s) != 1)
      out.push_back(name(s) + " is not listed once among its parent's children");
  }
  auto parentChild = [&](int a, int b) { return seg.segments[a].parent == b || seg.segments[b].parent == a; };
  const auto neighbors = triangleNeighbors(mesh.triangles);
  // Counts and connectivity.
  std::vector<int> count(S, 0), comp(F, -1);
  for (int l : seg.triangleSegment) ++count[l];
  std::vector<int> pieces(S, 0);
  for (int s0 = 0; s0 < F; ++s0) {
    if (comp[s0] >= 0) continue;
    const int l = seg.triangleSegment[s0];
    ++pieces[l];
    std::vector<int> stack{s0};
    comp[s0] = s0;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int u : neighbors[t])
        if (u >= 0 && comp[u] < 0 && seg.triangleSegment[u] == l) {
          comp[u] = s0;
          stack.push_back(u);
        }
    }
  }
  for (int s = 0; s < S; ++s) {
    if (count[s] != seg.segments[s].triangles)
      out.push_back(name(s) + " says " + std::to_string(seg.segments[s].triangles) + " triangles but has " + std::to_string(count[s]));
    if (pieces[s] != 1) out.push_back(name(s) + " is " + std::to_string(pieces[s]) + " connected pieces, not one");
  }
  // Adjacency = tree, even at single vertices.
  std::vector<std::vector<int>> around(mesh.vertexCount());
  for (int t = 0; t < F; ++t)
    for (int v : mesh.triangles[t]) {
      auto& a = around[v];
      if (std::find(a.begin(), a.end(), seg.triangleSegment[t]) == a.end()) a.push_back(seg.triangleSegment[t]);
    }
  std::set<std::pair<int, int>> reported;
  for (int v = 0; v < mesh.vertexCount(); ++v)
    for (std::size_t i = 0; i < around[v].size(); ++i)
      for (std::size_t j = i + 1; j < around[v].size(); ++j) {
        const auto [a, b] = std::minmax(around[v][i], around[v][j]);
        if (!parentChild(a, b) && reported.emplace(a, b).second)
          out.push_back(name(a) + " and " + name(b) + " touch at vertex " + std::to_string(v) + " but are not parent and child");
      }
  // Loops, Euler characteristic, types.
  for (int s = 0; s < S; ++s) {
    const Segment& g = seg.segments[s];
    std::vector<std::string> loopProblems;
    const auto loops = boundaryLoopsOf(s, mesh.triangles, neighbors, seg.triangleSegment, mesh.positions, &loopProblems);
    for (auto& p : loopProblems) out.push_back(p);
    std::map<int, int> perNeighbour;
    for (const auto& l : loops) ++perNeighbour[l.otherSegment];
    for (auto [o, n] : perNeighbour)
      if (n != 1 && o >= 0) out.push_back(name(s) + " meets " + name(o) + " along " + std::to_string(n) + " loops, not one");
    if (g.parent >= 0 && !perNeighbour.count(g.parent)) out.push_back(name(s) + " does not touch its parent");
    for (int c : g.children)
      if (!perNeighbour.count(c)) out.push_back(name(s) + " does not touch its child " + name(c));
    if (g.boundaries.size() != loops.size())
      out.push_back(name(s) + " stores " + std::to_string(g.boundaries.size()) + " loops but has " + std::to_string(loops.size()));
    std::set<int> loopVertices;
    for (std::size_t i = 0; i < g.boundaries.size(); ++i) {
      const BoundaryLoop& b = g.boundaries[i];
      const int expected = g.parent >= 0 ? (i == 0 ? g.parent : (i - 1 < g.children.size() ? g.children[i - 1] : -2))
                                         : (i < g.children.size() ? g.children[i] : -2);
      if (b.segment != s || b.otherSegment != expected) out.push_back(name(s) + ": loop " + std::to_string(i) + " is filed under the wrong segments");
      // Equal (cyclically) to the mesh's loop towards the same neighbour: same orientation.
      const BoundaryLoop* m = nullptr;
      for (const auto& l : loops)
        if (l.otherSegment == b.otherSegment) m = &l;
      bool same = m && m->vertices.size() == b.vertices.size() && !b.vertices.empty();
      if (same) {
        auto it = std::find(m->vertices.begin(), m->vertices.end(), b.vertices[0]);
        same = it != m->vertices.end();
        const std::size_t off = it - m->vertices.begin();
        for (std::size_t k = 0; same && k < b.vertices.size(); ++k)
          same = m->vertices[(off + k) % m->vertices.size()] == b.vertices[k];
      }
      if (!same) out.push_back(name(s) + ": stored loop " + std::to_string(i) + " is not the mesh's loop with the segment on its left");
      for (int v : b.vertices)
        if (!loopVertices.insert(v).second) {
          out.push_back(name(s) + ": vertex " + std::to_string(v) + " lies twice on its loops (not simple, or two loops share it)");
          break;
        }
    }
    const int b = static_cast<int>(g.boundaries.size());
    const Segment::Type type = b <= 1 ? Segment::Bag : b == 2 ? Segment::Tube : Segment::Vest;
    if (g.type != type) out.push_back(name(s) + " has the wrong type");
    // Euler characteristic of the segment's triangles.
    std::set<int> verts;
    std::set<std::pair<int, int>> edges;
    for (int t = 0; t < F; ++t) {
      if (seg.triangleSegment[t] != s) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.triangles[t][k], c = mesh.triangles[t][(k + 1) % 3];
        verts.insert(a);
        edges.insert(std::minmax(a, c));
      }
    }
    const int chi = static_cast<int>(verts.size()) - static_cast<int>(edges.size()) + count[s];
    if (chi != 2 - static_cast<int>(loops.size()))
      out.push_back(name(s) + " has Euler characteristic " + std::to_string(chi) + " with " + std::to_string(loops.size()) +
                    " boundaries: not a sphere with holes");
  }
  return out;
}

}  // namespace sm
