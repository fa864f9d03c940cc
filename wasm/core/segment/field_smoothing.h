// Crease-aware Laplacian smoothing of a vertex field: the "smoothed exact boundary" of the
// reference (§4.2) with Katz & Tal's preference for cuts along concave creases.
//
// Each step replaces an active vertex's value by (1-μ)·f(v) + μ·Σ c_e f(u) / Σ c_e over its edges,
// with conductance c_e = 1 / (1 + λ · ang_e / mean ang), ang_e the angular distance of the dual
// arc across the edge (large across concave creases, small across convex ones). A crease thus
// acts as a resistor: the field keeps its drop there, and the zero level set drifts onto it.
// λ = 0 gives plain umbrella smoothing, which only straightens the cut.
//
// Crease snapping (snapFieldToCreases) moves the cut only inside the triangles it already
// crosses: f(v) ← f(v)·(1 - κ·K(v)), K(v) = min(1, 2·max over v's concave edges of (1 - cos α))
// (K = 1 from a 60° concave crease on). Scaling by a positive factor keeps every vertex's side,
// so the crossing on an edge slides towards the creased end and no triangle changes side.
//
// Measured on the six single-surface corpus characters (ranges over the six of boundary
// balance / median zigzag, Dominant field, keepShare 0.05):
//   no smoothing, no snapping       0.02-0.32 / 1.02-1.13
//   snapping κ = 0.5 (the default)  0.03-0.33 / 1.02-1.16
//   snapping κ = 0.9                0.05-0.36 / 1.02-1.26 (deer over the 1.25 bound)
//   1 smoothing step, λ = 4, no snap 0.09-0.38 / 1.01-1.19  (3 steps were worse still)
// (naive labelling: 0.20-0.75.)
// Smoothing moves the whole cut off the weight crossing and did not straighten it, so it is off
// by default (an option, tested); snapping moves it only next to concave creases and is on.
#pragma once

#include <cstdint>
#include <vector>

#include "character/character.h"
#include "segment/dual_graph.h"

namespace sm {

struct FieldSmoothingOptions {
  int iterations = 0;   // Jacobi steps, >= 0 (0: off, see the figures above)
  double step = 0.5;    // μ in (0, 1]
  double crease = 4.0;  // λ >= 0
  double snap = 0.5;    // κ in [0, 1): crease snapping, 0 = off
};

/// Per vertex crease strength K(v) in [0, 1] (see above). Cost: O(F).
std::vector<double> vertexCreaseStrength(const Mesh& mesh, const DualGraph& graph);

/// f(v) ← f(v)·(1 - snap·K(v)) at active vertices. Cost: O(V).
void snapFieldToCreases(const std::vector<double>& creaseStrength, std::vector<double>& values,
                        const std::vector<uint8_t>& active, double snap);

/// Smooths `values` (one per vertex) in place at vertices with active[v] set. Cost: O(E · iterations).
void smoothFieldAcrossCreases(const Mesh& mesh, const DualGraph& graph, std::vector<double>& values,
                              const std::vector<uint8_t>& active, const FieldSmoothingOptions& options);

}  // namespace sm
