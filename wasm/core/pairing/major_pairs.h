// Validating a pairing of major joints for sphere merging and alignment (stages 3–4, reference
// §6.1–6.2; METHOD.md §3).
//
// A pairing (suggest_pairs.h) names joints; stages 3–4 work on segments and their spheres. A pair
// is usable only if both its joints own a segment (a joint without triangles is contracted into
// an ancestor's segment and has no sphere of its own), the two root segments are paired with each
// other, no joint is used twice, and ancestry is preserved both ways: a_i is an ancestor of a_j
// exactly when b_i is an ancestor of b_j. Ancestry is judged on the SEGMENT trees, not on the
// skeletons: the spheres follow the segment tree, which may hang a segment under another parent
// than its joint's skeleton parent (Segmentation::reparented: several skeleton roots, IK-parented
// feet, parts that do not touch their skeleton parent). A pairing that agrees on the skeletons
// can therefore be refused, and one that disagrees on them accepted.
//
// When ancestry is preserved both ways, the paired segments form the same tree on both sides: the
// major tree, in which each pair's parent is the pair of its nearest paired proper ancestor
// segment. Every other segment merges into the sphere of its nearest paired ancestor (itself
// included), which stage 3 does by replaying its insertions in the parent's shield region.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "character/character.h"
#include "pairing/suggest_pairs.h"
#include "segment/segmentation.h"

namespace sm {

struct MajorPair {
  int jointA = -1, jointB = -1;      // the paired joints (Skeleton::joints indices)
  int segmentA = -1, segmentB = -1;  // the segment each owns (Segmentation::segments indices)
  int parent = -1;                   // index into MajorPairs::pairs of the parent pair, -1 for the root pair
};

struct MajorPairs {
  /// In the pairing's order (pairs[i] is the pairing's i-th pair).
  std::vector<MajorPair> pairs;
  int root = -1;  // index into pairs of the pair of the two root segments
  /// Per segment of A (of B), the index into pairs of the major sphere it belongs to: its own pair
  /// if its joint is paired, else that of its nearest paired ancestor segment.
  std::vector<int> majorOfSegmentA, majorOfSegmentB;
};

/// Checks `pairing` against both segment trees and returns the major pairs, their segments and
/// the major tree. `segA` must be `a`'s segmentation (segmentCharacter(a)) and `segB` `b`'s.
/// Throws InputError naming the pair and the reason for the first problem found, in this order
/// (all but a foreign segmentation as PairingError, whose `pair` is the index of the pair named,
/// -1 for the roots):
///  - a joint index out of range, or a segmentation that does not belong to its character;
///  - per pair in order: a joint used twice ("pair (X, Y): X of A is used twice, also in pair
///    (X, Z)"); a joint that owns no segment ("pair (X, Y): Y of B owns no segment (it is
///    contracted into W's)");
///  - "the roots are not paired: ..." unless the joints of the two root segments form a pair;
///  - ancestry ("pair (Xj, Yj): Xi is an ancestor of Xj in A's segment tree but Yi is not an
///    ancestor of Yj in B's", either way round; when a re-parented segment is why a segment tree
///    disagrees with its skeleton, the message names it).
/// Cost: O(P² · D + S) for P pairs, D the depth of the segment trees and S segments.
MajorPairs validateMajorPairs(const Pairing& pairing, const Character& a, const Segmentation& segA,
                              const Character& b, const Segmentation& segB);

/// A pairing made valid for stages 3–4 (a suggestion works on skeletons; the spheres follow the
/// segment trees): the root segments' joints paired first, then every pair of `pairing` in its
/// order that validateMajorPairs still accepts with the pairs kept so far (pairs naming a joint
/// that owns no segment, or breaking ancestry on a segment tree, are dropped). The result always
/// validates. Cost: O(P² · S) for P pairs, S segments.
Pairing fitPairingToSegments(const Pairing& pairing, const Character& a, const Segmentation& segA,
                             const Character& b, const Segmentation& segB);

/// {"pairs": P, "major_tree": [{"a", "b", "parent": [a, b] or null, "merged_a": [...],
/// "merged_b": [...]}, ...]} in the pairing's order, joints by Skeleton::jointName; merged_* are
/// the joints of the segments (not paired) that merge into the pair's sphere.
nlohmann::json majorPairsToJson(const MajorPairs& major, const Skeleton& a, const Segmentation& segA,
                                const Skeleton& b, const Segmentation& segB);

}  // namespace sm
