#include "io/summary.h"

#include "mesh/topology.h"

namespace sm {

nlohmann::json summarize(const Character& c) {
  using nlohmann::json;
  const TopologyReport topo = analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
  json j;
  j["name"] = c.name;
  j["vertices"] = c.mesh.vertexCount();
  j["triangles"] = c.mesh.triangleCount();
  j["joints"] = c.skeleton.joints.size();
  j["pieces"] = topo.pieces;
  j["holes"] = topo.holes;
  j["non_manifold_edges"] = topo.nonManifoldEdges;
  j["non_manifold_vertices"] = topo.nonManifoldVertices;
  j["inconsistent_edges"] = topo.inconsistentEdges;
  j["boundary_edges"] = topo.boundaryEdges;
  j["euler_characteristic"] = topo.eulerCharacteristic;
  j["genus"] = topo.genus;
  j["closed"] = topo.closed();
  j["manifold"] = topo.manifold();
  j["single_surface"] = topo.isSphere();
  j["largest_piece_triangles"] = topo.largestPieceTriangles;

  json clips = json::array();
  for (const Clip& clip : c.clips)
    clips.push_back({{"name", clip.name},
                     {"duration", clip.duration},
                     {"channels", clip.channels.size()},
                     {"source_animations", clip.sourceAnimations}});
  j["clips"] = clips;
  j["materials"] = c.materials.size();
  j["textures"] = c.textures.size();
  j["images"] = c.images.size();
  j["has_uvs"] = c.mesh.hasUVs();
  j["has_normals"] = c.mesh.hasNormals();
  j["has_colors"] = c.mesh.hasColors();
  json accessories = json::array();
  for (const Accessory& a : c.accessories)
    accessories.push_back({{"name", a.name},
                           {"joint", a.joint >= 0 ? json(c.skeleton.jointName(a.joint)) : json(nullptr)},
                           {"vertices", a.mesh.vertexCount()},
                           {"triangles", a.mesh.triangleCount()}});
  j["accessories"] = accessories;

  json skeleton = json::array();
  for (int k = 0; k < static_cast<int>(c.skeleton.joints.size()); ++k) {
    const Vec3 p = c.skeleton.dressPosition(k);
    skeleton.push_back({{"name", c.skeleton.jointName(k)},
                        {"node", c.skeleton.nodes[c.skeleton.joints[k].node].sourceIndex},
                        {"parent", c.skeleton.joints[k].parent},
                        {"dress_position", {p.x(), p.y(), p.z()}}});
  }
  j["skeleton"] = skeleton;
  j["roots"] = c.skeleton.roots();
  j["main_root"] = c.skeleton.mainRoot();

  Vec3 lo = Vec3::Constant(0), hi = Vec3::Constant(0);
  if (!c.mesh.positions.empty()) {
    lo = hi = c.mesh.positions[0];
    for (const Vec3& p : c.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  j["bounds"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};

  const LoadReport& r = c.report;
  j["report"] = {{"source_vertices", r.sourceVertices},
                 {"source_triangles", r.sourceTriangles},
                 {"primitives", r.primitives},
                 {"skins", r.skins},
                 {"seam_vertices_merged", r.seamVerticesMerged},
                 {"weight_conflicts", r.weightConflicts},
                 {"max_weight_conflict", r.maxWeightConflict},
                 {"degenerate_triangles_dropped", r.degenerateTrianglesDropped},
                 {"accessory_triangles_dropped", r.accessoryTrianglesDropped},
                 {"duplicate_triangles", r.duplicateTriangles},
                 {"weight_conflict_pairs", r.weightConflictPairs},
                 {"animations_grouped", r.animationsGrouped},
                 {"warnings", r.warnings}};
  return j;
}

}  // namespace sm
