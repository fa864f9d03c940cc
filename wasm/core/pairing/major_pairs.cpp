#include "pairing/major_pairs.h"

#include <string>

#include "common/error.h"

namespace sm {
namespace {

/// One character's side of the check: its skeleton, its segment tree and, per joint, the segment
/// it owns (-1 when it owns none).
struct Side {
  const char* name;  // "A" or "B"
  const Skeleton& skeleton;
  const Segmentation& seg;
  std::vector<int> ownSegment;
  std::vector<int> pairOfSegment;  // per segment, index into the pairing of its pair, -1

  std::string joint(int j) const { return skeleton.jointName(j); }
  std::string segmentJoint(int s) const { return joint(seg.segments[s].joint); }

  /// True if segment s is a proper ancestor of segment t in the segment tree.
  bool segmentAncestor(int s, int t) const {
    for (int p = seg.segments[t].parent; p >= 0; p = seg.segments[p].parent)
      if (p == s) return true;
    return false;
  }
  /// The nearest paired segment at or above s (the root segment is paired once validated).
  int nearestPaired(int s) const {
    while (s >= 0 && pairOfSegment[s] < 0) s = seg.segments[s].parent;
    return s;
  }
  /// Why the segment tree disagrees with the skeleton about whether joint i is an ancestor of
  /// joint j: the re-parentings on j's segment-tree and skeleton paths up to the root, as
  /// " (A's segment tree re-hangs X under Y, ...)", or "" when both trees agree.
  std::string rehangHint(int i, int j) const {
    const bool inSegments = segmentAncestor(ownSegment[i], ownSegment[j]);
    if (inSegments == skeleton.isAncestor(i, j)) return "";
    std::string list;
    for (const Reparenting& r : seg.reparented) {
      bool onPath = false;
      for (int s = ownSegment[j]; s >= 0 && !onPath; s = seg.segments[s].parent)
        onPath = seg.segments[s].joint == r.joint;
      for (int k = j; k >= 0 && !onPath; k = skeleton.joints[k].parent) onPath = k == r.joint;
      if (onPath) list += (list.empty() ? "" : ", ") + joint(r.joint) + " under " + joint(r.newParent);
    }
    const std::string skeletonSays = skeleton.isAncestor(i, j) ? "is" : "is not";
    return std::string(" (in ") + name + "'s skeleton " + joint(i) + " " + skeletonSays + " an ancestor of " + joint(j) +
           (list.empty() ? "" : "; the segment tree re-hangs " + list) + ")";
  }
};

Side makeSide(const char* name, const Character& c, const Segmentation& seg) {
  const int J = static_cast<int>(c.skeleton.joints.size());
  const int S = static_cast<int>(seg.segments.size());
  const std::string where = std::string("the segmentation of ") + name + " ";
  if (S == 0) throw InputError(where + "has no segments");
  if (static_cast<int>(seg.jointSegment.size()) != J)
    throw InputError(where + "covers " + std::to_string(seg.jointSegment.size()) +
                     " joints but its skeleton has " + std::to_string(J) + ": not this character's");
  if (seg.segments[0].parent != -1) throw InputError(where + "does not start with its root segment");
  Side side{name, c.skeleton, seg, std::vector<int>(J, -1), std::vector<int>(S, -1)};
  for (int s = 0; s < S; ++s) {
    const Segment& g = seg.segments[s];
    if (g.joint < 0 || g.joint >= J || (s > 0 && (g.parent < 0 || g.parent >= S)))
      throw InputError(where + "has segment " + std::to_string(s) + " with a joint or parent out of range");
    side.ownSegment[g.joint] = s;
  }
  return side;
}

std::string pairName(const Pairing& p, int i, const Side& a, const Side& b) {
  return "pair (" + a.joint(p.pairs[i].first) + ", " + b.joint(p.pairs[i].second) + ")";
}

}  // namespace

MajorPairs validateMajorPairs(const Pairing& pairing, const Character& a, const Segmentation& segA,
                              const Character& b, const Segmentation& segB) {
  Side sa = makeSide("A", a, segA), sb = makeSide("B", b, segB);
  const int P = static_cast<int>(pairing.pairs.size());
  for (int i = 0; i < P; ++i) {
    const auto [ja, jb] = pairing.pairs[i];
    if (ja < 0 || ja >= static_cast<int>(sa.ownSegment.size()) || jb < 0 ||
        jb >= static_cast<int>(sb.ownSegment.size()))
      throw PairingError("pair " + std::to_string(i) + ": joint index out of range (" +
                         std::to_string(ja) + ", " + std::to_string(jb) + ")", i);
  }
  // Per pair: each joint used once, each joint owning a segment.
  for (int i = 0; i < P; ++i) {
    const std::string where = pairName(pairing, i, sa, sb) + ": ";
    for (Side* side : {&sa, &sb}) {
      const int j = side == &sa ? pairing.pairs[i].first : pairing.pairs[i].second;
      for (int k = 0; k < i; ++k)
        if ((side == &sa ? pairing.pairs[k].first : pairing.pairs[k].second) == j)
          throw PairingError(where + side->joint(j) + " of " + side->name + " is used twice, also in " +
                             pairName(pairing, k, sa, sb), i);
      const int s = side->ownSegment[j];
      if (s < 0)
        throw PairingError(where + side->joint(j) + " of " + side->name +
                           " owns no segment (it is contracted into " +
                           side->segmentJoint(side->seg.jointSegment[j]) + "'s)", i);
      side->pairOfSegment[s] = i;
    }
  }
  // The root segments paired with each other.
  const int rootA = sa.pairOfSegment[0], rootB = sb.pairOfSegment[0];
  if (rootA < 0 || rootA != rootB) {
    auto describe = [&](const Side& side, int pair, const Side& other) {
      return std::string(side.name) + "'s root segment is " + side.segmentJoint(0) + "'s (" +
             (pair < 0 ? std::string("not paired")
                       : "paired with " + other.joint(&side == &sa ? pairing.pairs[pair].second
                                                                   : pairing.pairs[pair].first)) +
             ")";
    };
    throw PairingError("the roots are not paired: " + describe(sa, rootA, sb) + ", " +
                       describe(sb, rootB, sa), -1);
  }
  // Ancestry, both ways, on the segment trees.
  MajorPairs out;
  out.pairs.resize(P);
  for (int j = 0; j < P; ++j) {
    const auto [aj, bj] = pairing.pairs[j];
    for (int i = 0; i < P; ++i) {
      if (i == j) continue;
      const auto [ai, bi] = pairing.pairs[i];
      const bool inA = sa.segmentAncestor(sa.ownSegment[ai], sa.ownSegment[aj]);
      const bool inB = sb.segmentAncestor(sb.ownSegment[bi], sb.ownSegment[bj]);
      if (inA == inB) continue;
      const Side& yes = inA ? sa : sb;
      const Side& no = inA ? sb : sa;
      const int yi = inA ? ai : bi, yj = inA ? aj : bj, ni = inA ? bi : ai, nj = inA ? bj : aj;
      throw PairingError(pairName(pairing, j, sa, sb) + ": " + yes.joint(yi) + " is an ancestor of " +
                         yes.joint(yj) + " in " + yes.name + "'s segment tree but " + no.joint(ni) +
                         " is not an ancestor of " + no.joint(nj) + " in " + no.name + "'s" +
                         yes.rehangHint(yi, yj) + no.rehangHint(ni, nj), j);
    }
    MajorPair& m = out.pairs[j];
    m.jointA = aj, m.jointB = bj;
    m.segmentA = sa.ownSegment[aj], m.segmentB = sb.ownSegment[bj];
  }
  // The major tree: each pair's nearest paired proper ancestor, the same pair on both sides.
  out.root = rootA;
  for (int j = 0; j < P; ++j) {
    MajorPair& m = out.pairs[j];
    if (j == rootA) continue;
    const int pa = sa.nearestPaired(segA.segments[m.segmentA].parent);
    const int pb = sb.nearestPaired(segB.segments[m.segmentB].parent);
    SM_ASSERT(pa >= 0 && pb >= 0 && sa.pairOfSegment[pa] == sb.pairOfSegment[pb],
              "the major trees of A and B differ at " + pairName(pairing, j, sa, sb));
    m.parent = sa.pairOfSegment[pa];
  }
  for (const Side* side : {&sa, &sb}) {
    std::vector<int>& major = side == &sa ? out.majorOfSegmentA : out.majorOfSegmentB;
    major.resize(side->seg.segments.size());
    for (std::size_t s = 0; s < major.size(); ++s)
      major[s] = side->pairOfSegment[side->nearestPaired(static_cast<int>(s))];
  }
  return out;
}

nlohmann::json majorPairsToJson(const MajorPairs& major, const Skeleton& a, const Segmentation& segA,
                                const Skeleton& b, const Segmentation& segB) {
  using nlohmann::json;
  json tree = json::array();
  for (std::size_t i = 0; i < major.pairs.size(); ++i) {
    const MajorPair& m = major.pairs[i];
    auto merged = [&](const std::vector<int>& majorOf, const Segmentation& seg, const Skeleton& sk,
                      int own) {
      json list = json::array();
      for (std::size_t s = 0; s < majorOf.size(); ++s)
        if (majorOf[s] == static_cast<int>(i) && static_cast<int>(s) != own)
          list.push_back(sk.jointName(seg.segments[s].joint));
      return list;
    };
    const json parent =
        m.parent < 0 ? json(nullptr)
                     : json::array({a.jointName(major.pairs[m.parent].jointA),
                                    b.jointName(major.pairs[m.parent].jointB)});
    tree.push_back({{"a", a.jointName(m.jointA)},
                    {"b", b.jointName(m.jointB)},
                    {"parent", parent},
                    {"merged_a", merged(major.majorOfSegmentA, segA, a, m.segmentA)},
                    {"merged_b", merged(major.majorOfSegmentB, segB, b, m.segmentB)}});
  }
  return {{"pairs", major.pairs.size()}, {"major_tree", tree}};
}

Pairing fitPairingToSegments(const Pairing& pairing, const Character& a, const Segmentation& segA,
                             const Character& b, const Segmentation& segB) {
  Pairing fitted;
  fitted.pairs.emplace_back(segA.segments.at(0).joint, segB.segments.at(0).joint);
  validateMajorPairs(fitted, a, segA, b, segB);  // the roots alone always validate (or the input is bad)
  for (const auto& pair : pairing.pairs) {
    if (pair.first == fitted.pairs[0].first || pair.second == fitted.pairs[0].second) continue;
    fitted.pairs.push_back(pair);
    try {
      validateMajorPairs(fitted, a, segA, b, segB);
    } catch (const InputError&) {
      fitted.pairs.pop_back();
    }
  }
  return fitted;
}

}  // namespace sm
