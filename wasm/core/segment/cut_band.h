// From a cut along mesh edges (the minimum cut's triangle sides, fuzzy_min_cut.h) to a vertex
// field whose zero level set passes where the weights cross, close to that cut.
//
// Ring 0 are the vertices on the side boundary (used by a child-side triangle and by another
// one); the band is every vertex within `rings` edge rings of ring 0. With s(v) = +1 on vertices
// used by child-side triangles only and -1 elsewhere:
//    g(v) = f(v)                         in the band,
//    g(v) = s(v) · max(s(v) · f(v), m)   outside it (m = `floor`: the min-cut side, kept at
//                                        least m away from zero; f itself where it agrees).
// Cutting along g = 0 (level_set_cut.h) then follows the weight crossing f = 0 through triangles
// wherever it lies in the band, and elsewhere runs inside the band's last ring on the side the
// minimum cut chose: the boundary moves from mesh edges to where the weights cross, by at most
// `rings` rings, and the surface is unchanged.
#pragma once

#include <cstdint>
#include <vector>

#include "character/character.h"

namespace sm {

/// g as above, one value per vertex. Cost: O(F).
std::vector<double> bandCutField(const Mesh& mesh, const std::vector<uint8_t>& childSide,
                                 const std::vector<double>& field, int rings, double floor);

}  // namespace sm
