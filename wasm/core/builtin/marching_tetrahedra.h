// Polygonization of an implicit surface by marching tetrahedra on a regular grid.
//
// Every grid cube is split into the six Kuhn (Freudenthal) tetrahedra around its main diagonal,
// a conforming triangulation of space, and the zero set of the field's linear interpolation over
// each tetrahedron is emitted (0, 1 or 2 triangles). Values are classified strictly (f < 0 is
// inside), a symbolic perturbation that keeps the result generic: the output is always a closed,
// oriented 2-manifold (several pieces possibly), with one vertex per crossed grid edge, welded by
// construction. Triangles may be tiny or thin (vertices close to grid nodes); improve them
// afterwards (see isotropic_remesh.h).
#pragma once

#include <array>
#include <vector>

#include "builtin/implicit_surface.h"
#include "common/math.h"

namespace sm::builtin {

struct TriangleSoup {
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside (f > 0)
};

struct MarchingTetrahedraOptions {
  double step = 0.01;  // grid spacing, metres; must be > 0
  int margin = 2;      // grid cells added around the surface bounds on every side
};

/// Polygonizes the zero set of `surface` inside its bounds (plus the margin; the field must be
/// positive there). Cost: one field evaluation per grid node, O(nodes) memory.
TriangleSoup marchingTetrahedra(const ImplicitSurface& surface,
                                const MarchingTetrahedraOptions& options = {});

}  // namespace sm::builtin
