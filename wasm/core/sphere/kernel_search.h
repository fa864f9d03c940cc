// Where to put a vertex on the sphere: the kernel point of lowest Eq. 5.2 distortion among
// barycentric samples (reference ch. 5.2 and Alg. 5).
//
// A position x is in the spherical kernel of vertex v if every triangle around v, with v at x,
// is strictly counter-clockwise on the sphere (exact predicate, mesh/predicates.h). Samples
// p = (t1·a + t2·b + (1 − t1 − t2)·c) / |…| are taken on a grid of step 1/n over each given
// triangle (interior points only); samples outside the kernel are rejected. The best sample is then
// refined by a small pattern search (steps halving) that never leaves the kernel.
#pragma once

#include <array>
#include <vector>

#include "common/math.h"
#include "mesh/predicates.h"
#include "sphere/progressive_mesh.h"

namespace sm {

struct KernelSearchOptions {
  /// The shape factor of Eq. 5.2. SphereAspect: AR(t_s), the aspect ratio of the spherical
  /// (chord) triangle, as the text writes it — it pulls every triangle towards equilateral
  /// whatever its 3D shape. MapConformality: the aspect ratio of the linear map from the 3D
  /// triangle to its chord triangle, (σ1² + σ2²) / (2 σ1 σ2) (1 when the shape is kept up to
  /// scale; equal to AR(t_s) for an equilateral 3D triangle): the same regularity relative to
  /// the input, which low-poly meshes with long and cut triangles need.
  enum class Shape { SphereAspect, MapConformality };
  Shape shape = Shape::SphereAspect;
  double theta1 = 1;         // Eq. 5.2 exponent of the area balance term
  double theta2 = 4;         // Eq. 5.2 exponent of the aspect ratio
  int sampleDivisions = 8;   // n: grid step 1/n per triangle, >= 2
  int refineSteps = 4;       // pattern-search halvings after the best sample, >= 0
  /// A kernel point must also keep every triangle around the vertex well shaped:
  /// det(x, p, q) >= margin · (longest chord)² (about the sine of the smallest angle). Without
  /// it, samples that round onto a kernel border leave slivers no later insertion can work
  /// next to. 0 = the exact sign alone.
  double margin = 1e-5;
};

/// Reusable scratch for kernel queries on one mesh (no allocation per query once warm).
class KernelSearch {
 public:
  KernelSearch(const ProgressiveMesh& mesh, const std::vector<Vec3>& position, std::vector<Vec3>& sphere,
               const KernelSearchOptions& options);

  /// Prepares queries for vertex v: caches the 3D areas and the corners of its triangles. With
  /// `placed`, v's current position counts: where one of its triangles is already below the
  /// margin, positions at least as well shaped as the current one are accepted (so that
  /// re-placing can fatten a sliver instead of being locked by it).
  void setVertex(int v, bool placed = false);
  /// Eq. 5.2 for v at unit vector x; +inf if x is outside v's kernel.
  double distortion(const Vec3& x);
  /// Sets the margin (KernelSearchOptions::margin) for the following queries.
  void setMargin(double margin) { margin_ = floor_ = margin; }
  double margin() const { return margin_; }
  /// Eq. 5.2's k (3D area per unit sphere area). 0 (the default) = the text's local k over the
  /// vertex's 1-ring; > 0 = this sphere-wide value (see EmbedOptions::areaScale).
  void setAreaScale(double k) { areaScale_ = k; }
  void setShape(KernelSearchOptions::Shape shape) { options_.shape = shape; }
  /// Best kernel point among the samples of `triangles` (three unit vectors each) and, if
  /// `current` is given, the current position. Returns false if no sample is in the kernel.
  bool best(const std::vector<std::array<Vec3, 3>>& triangles, const Vec3* current, Vec3& out, double& cost);

 private:
  const ProgressiveMesh& mesh_;
  const std::vector<Vec3>& position_;
  std::vector<Vec3>& sphere_;
  KernelSearchOptions options_;
  /// One triangle (v, p, q) around the vertex, with what does not depend on where v goes: the
  /// queries for one vertex (hundreds of them) then cost one cross product fewer per triangle.
  struct Corner {
    int p = -1, q = -1;
    OrientSphereEdge edge;  // (p, q): the orientation of (x, p, q), and p × q
    double pDotQ = 0;       // p · q, in the spherical area's denominator
    double pqChord2 = 0;    // |p − q|²
  };
  int vertex_ = -1;
  std::vector<Corner> corners_;
  std::vector<double> area3d_, areaS_, aspect_;
  std::vector<Eigen::Matrix2d> inverseEdges_;  // per triangle: inverse of its 3D edge matrix in a local frame
  double areaFloor3d_ = 0;
  double margin_ = 0;
  double floor_ = 0;  // the shape margin in force for the current vertex (<= margin_)
  double areaScale_ = 0;
};

}  // namespace sm
