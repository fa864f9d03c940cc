// Whether a set of boundary loops on one sphere can be the boundaries of one bijective embedding:
// each loop simple and no two loops crossing (issue 5). The exact alignment moves a sphere's
// loops to targets blended from both characters' loops; each side's own loops are disjoint, but a
// blend of two disjoint layouts need not be (measured on fox↔husky's and deer↔husky's roots: the
// half-way loops of two children 0.015 rad apart cross), and then no map without a fold reaches
// them. The loops are polylines of great arcs between consecutive points.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/math.h"

namespace sm {

struct LoopSeparation {
  int crossings = 0;  // pairs of edges that cross properly (of one loop or of two), by the exact predicate
  double gap = 1e9;   // rad: the least arc from a vertex of one loop to an edge of another (1e9: one loop)
  /// Simple, disjoint loops.
  bool separate() const { return crossings == 0; }
  /// Per pair of loops i <= j (i == j: the loop with itself): crossings, and gap (i != j).
  int loops = 0;
  std::vector<int> pairCrossings;
  std::vector<double> pairGap;
  int crossingsBetween(int i, int j) const { return pairCrossings[std::min(i, j) * loops + std::max(i, j)]; }
  double gapBetween(int i, int j) const { return pairGap[std::min(i, j) * loops + std::max(i, j)]; }
};

/// Crossings and gap of `loops` (unit vectors, each in loop order, every edge shorter than π/2).
/// Cost: O(E²) for E edges in all, a bounding test cutting most edge pairs.
LoopSeparation loopSeparation(std::span<const std::vector<Vec3>> loops);

/// p moved toward c along their great arc to `share` of its arc from c (the polar angle about c
/// kept). Cost: O(1).
Vec3 shrinkAbout(const Vec3& c, const Vec3& p, double share);

struct LoopShrinkOptions {
  double step = 0.9;   // factor per round, in (0, 1)
  double floor = 0.3;  // least share of a loop's radii, in (0, 1]
};

/// Shares (one per loop) that make `loops` separate with every gap at least minGap when each loop
/// i with shrinkable[i] is shrunk about centres[i] (read only for those; shrinkAbout: a loop star-shaped about its
/// centre stays so, and inside where it was). Each round shrinks by options.step the smaller (by
/// mean arc from its centre) shrinkable loop of every pair too near. Empty when that fails: a
/// loop crosses itself, a pair too near has no shrinkable loop, or a share would go below
/// options.floor. Cost: O(E²) per round, as loopSeparation.
std::vector<double> shrinkToSeparate(std::span<const std::vector<Vec3>> loops, std::span<const Vec3> centres,
                                     std::span<const uint8_t> shrinkable, double minGap,
                                     const LoopShrinkOptions& options = {});

}  // namespace sm
