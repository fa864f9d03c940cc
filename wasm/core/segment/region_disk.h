// Turning a candidate set of triangles into a topological disk inside an available region.
//
// Used for every child segment: the candidate is the positive side of the child's cut field
// inside its parent's remaining region. The result is a set R of triangles with
//  - R inside `available`, and no vertex of R on the border of `available` (so R's loop shares no
//    vertex with the parent's other loops and R never touches another segment);
//  - R edge-connected (the component with the largest seed score is kept; the others go back to
//    the parent);
//  - the complement of R edge-connected (holes are filled into R);
//  - no pinch vertex (each vertex has at most one outgoing boundary half-edge of R).
// On a genus-0 surface such an R is a disk whose boundary is one simple closed loop. Where the
// candidate violates this, the offending triangles are peeled off and the steps repeated.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace sm {

struct DiskInput {
  const std::vector<std::array<int, 3>>* triangles = nullptr;
  const std::vector<std::array<int, 3>>* neighbors = nullptr;  // triangleNeighbors
  int vertexCount = 0;
  std::vector<uint8_t> available;  // per triangle
  std::vector<uint8_t> candidate;  // per triangle (only available ones count)
  std::vector<double> seedScore;   // per triangle: which component of the candidate to keep
  std::vector<double> outsideScore;  // per triangle: which complement piece is the outside when
                                     // every triangle is available
  int maxRounds = 200;
};

/// Returns the disk (per triangle flag), or all zeros when none could be made (the candidate is
/// empty, covers everything, or peeling ate it). Cost: O(F) per round.
std::vector<uint8_t> extractDisk(const DiskInput& in);

}  // namespace sm
