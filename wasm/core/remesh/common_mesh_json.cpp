#include "remesh/common_mesh_json.h"

#include "mesh/surface_distance.h"
#include "mesh/weld.h"

namespace sm {

CommonMeshExactness measureExactness(const CommonMesh& mesh, const Character& a, const Character& b) {
  CommonMeshExactness e;
  e.diagonalA = boundingBoxDiagonal(a.mesh.positions);
  e.diagonalB = boundingBoxDiagonal(b.mesh.positions);
  const double da = hausdorffDistance(mesh.positionA, mesh.triangles, a.mesh.positions, a.mesh.triangles);
  const double db = hausdorffDistance(mesh.positionB, mesh.triangles, b.mesh.positions, b.mesh.triangles);
  e.hausdorffA = e.diagonalA > 0 ? da / e.diagonalA : da;
  e.hausdorffB = e.diagonalB > 0 ? db / e.diagonalB : db;
  return e;
}

nlohmann::json commonMeshToJson(const CommonMesh& mesh, const CommonMeshExactness& exactness, int pairs) {
  const TopologyReport topo = commonMeshTopology(mesh);
  nlohmann::json spheres = nlohmann::json::array();
  std::vector<int> perPair(pairs, 0);
  for (int p : mesh.trianglePair) ++perPair[p];
  for (int n : perPair) spheres.push_back({{"triangles", n}});
  return {{"common_vertices", mesh.positionA.size()},
          {"common_triangles", mesh.triangles.size()},
          {"hausdorff_a", exactness.hausdorffA},
          {"hausdorff_b", exactness.hausdorffB},
          {"diagonal_a", exactness.diagonalA},
          {"diagonal_b", exactness.diagonalB},
          {"inverted", mesh.inverted},
          {"crossings", mesh.crossings},
          {"flips", mesh.flips},
          {"closed", topo.closed()},
          {"manifold", topo.manifold()},
          {"genus", topo.genus},
          {"pieces", topo.pieces},
          {"remesh_seconds", mesh.seconds},
          {"spheres", spheres}};
}

}  // namespace sm
