#include "builtin/creature_builder.h"

#include <algorithm>

#include "builtin/dominant_regions.h"
#include "builtin/isotropic_remesh.h"
#include "builtin/largest_piece.h"
#include "builtin/marching_tetrahedra.h"
#include "builtin/planar_uv_atlas.h"
#include "common/error.h"
#include "mesh/topology.h"

namespace sm::builtin {

namespace {

std::vector<Vec3f> smoothCornerNormals(const std::vector<Vec3>& P,
                                       const std::vector<std::array<int, 3>>& T) {
  std::vector<Vec3> vn(P.size(), Vec3::Zero());
  for (const auto& t : T) {
    const Vec3 n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);  // area-weighted
    for (int v : t) vn[v] += n;
  }
  std::vector<Vec3f> out;
  out.reserve(3 * T.size());
  for (const auto& t : T)
    for (int v : t) {
      const double len = vn[v].norm();
      out.push_back((len > 0 ? Vec3(vn[v] / len) : Vec3(0, 1, 0)).cast<float>());
    }
  return out;
}

}  // namespace

Character buildCreature(const CreatureSpec& spec) {
  const ImplicitSurface surface(spec.solids);
  MarchingTetrahedraOptions mt;
  mt.step = spec.gridStep;
  TriangleSoup soup = marchingTetrahedra(surface, mt);
  keepLargestPiece(soup);
  IsotropicRemeshOptions rm;
  rm.targetEdge = spec.targetEdge;
  rm.iterations = spec.remeshIterations;
  isotropicRemesh(soup, surface, rm);

  const TopologyReport topo =
      analyzeTopology(static_cast<int>(soup.positions.size()), soup.triangles);
  SM_ASSERT(topo.isSphere(), "built-in '" + spec.name + "' is not a genus-0 closed manifold");

  Character c;
  c.name = spec.name;
  // Skin against the solids where they are, then ground everything on y = 0.
  c.skin = skinFromSolids(soup.positions, spec.solids, static_cast<int>(spec.joints.size()),
                          spec.skin);
  connectDominantRegions(soup.triangles, static_cast<int>(soup.positions.size()), c.skin);
  double minY = soup.positions[0].y();
  for (const Vec3& p : soup.positions) minY = std::min(minY, p.y());
  const Vec3 shift(0, -minY, 0);
  for (Vec3& p : soup.positions) p += shift;
  std::vector<JointSpec> joints = spec.joints;
  for (JointSpec& j : joints) j.position += shift;

  c.mesh.positions = std::move(soup.positions);
  c.mesh.triangles = std::move(soup.triangles);
  c.mesh.triangleMaterial.assign(c.mesh.triangles.size(), 0);
  c.mesh.cornerNormals = smoothCornerNormals(c.mesh.positions, c.mesh.triangles);
  c.mesh.cornerUVs = planarAtlasUVs(c.mesh.positions, c.mesh.triangles);

  c.skeleton = buildSkeleton(joints);
  c.clips.push_back(makeWalkCycle(c.skeleton, spec.walk));

  Material m;
  m.name = spec.name + "Skin";
  m.baseColorTexture = 0;
  m.metallicFactor = 0.0;
  m.roughnessFactor = 0.8;
  c.materials.push_back(m);
  Texture tex;
  tex.image = 0;
  tex.magFilter = 9729;  // LINEAR
  tex.minFilter = 9987;  // LINEAR_MIPMAP_LINEAR
  c.textures.push_back(tex);
  Image img;
  img.name = spec.name + "Texture";
  img.mimeType = "image/png";
  img.bytes = creatureTexturePng(spec.texture);
  c.images.push_back(std::move(img));
  return c;
}

}  // namespace sm::builtin
