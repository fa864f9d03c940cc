#include "io/morph_glb.h"

#include "io/gltf_save.h"

namespace sm {

std::vector<uint8_t> morphGlb(const CommonMesh& mesh, const Character& a, const SphereParameterization& pa,
                              const Character& b, const SphereParameterization& pb, const Similarity& placement) {
  CommonSide sideA = commonSide(mesh, Side::A, pa);
  const CommonSide sideB = commonSide(mesh, Side::B, pb);
  Character out = a.copy();
  out.mesh = std::move(sideA.mesh);
  out.skin = std::move(sideA.skin);

  SaveOptions options;
  const std::size_t corners = 3 * mesh.triangles.size();
  // Each attribute is filled in a vector of its own and handed over whole: no reference into
  // options.cornerAttributes outlives a push_back that may move it.
  auto add = [&](const char* semantic, int components, bool unsignedShort, std::vector<float> values) {
    options.cornerAttributes.push_back({semantic, components, unsignedShort, std::move(values)});
  };
  auto perCorner = [&](int components) {
    std::vector<float> v;
    v.reserve(corners * components);
    return v;
  };
  const Mesh& mb = sideB.mesh;
  {
    std::vector<float> v = perCorner(3);
    for (std::size_t c = 0; c < corners; ++c) {
      const Vec3& p = mb.positions[mesh.triangles[c / 3][c % 3]];
      v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
    }
    add("_POSITION_B", 3, false, std::move(v));
  }
  {
    std::vector<float> v = perCorner(3);
    for (std::size_t c = 0; c < corners; ++c) {
      Vec3f n = Vec3f(0, 1, 0);
      if (mb.hasNormals()) {
        n = mb.cornerNormals[c];
      } else {
        const auto& t = mesh.triangles[c / 3];
        const Vec3 f = (mb.positions[t[1]] - mb.positions[t[0]]).cross(mb.positions[t[2]] - mb.positions[t[0]]);
        if (f.norm() > 0) n = f.normalized().cast<float>();
      }
      v.insert(v.end(), {n.x(), n.y(), n.z()});
    }
    add("_NORMAL_B", 3, false, std::move(v));
  }
  if (mb.hasUVs()) {
    std::vector<float> v = perCorner(2);
    for (std::size_t c = 0; c < corners; ++c) v.insert(v.end(), {mb.cornerUVs[c].x(), mb.cornerUVs[c].y()});
    add("_TEXCOORD_B", 2, false, std::move(v));
  }
  if (mb.hasColors()) {
    std::vector<float> v = perCorner(4);
    for (std::size_t c = 0; c < corners; ++c) v.insert(v.end(), mb.cornerColors[c].data(), mb.cornerColors[c].data() + 4);
    add("_COLOR_B", 4, false, std::move(v));
  }
  {
    std::vector<float> v = perCorner(1);
    for (std::size_t c = 0; c < corners; ++c) v.push_back(float(mb.triangleMaterial[c / 3]));
    add("_MATERIAL_B", 1, false, std::move(v));
  }
  {
    std::vector<float> joints = perCorner(4), weights = perCorner(4);
    for (std::size_t c = 0; c < corners; ++c) {
      const int vtx = mesh.triangles[c / 3][c % 3];
      const int from = sideB.skin.offsets[vtx], n = std::min(4, sideB.skin.influenceCount(vtx));
      float total = 0;
      for (int k = 0; k < n; ++k) total += sideB.skin.weights[from + k];
      for (int k = 0; k < 4; ++k) {
        joints.push_back(k < n ? float(sideB.skin.joints[from + k]) : 0.0f);
        weights.push_back(k < n && total > 0 ? sideB.skin.weights[from + k] / total : 0.0f);
      }
    }
    add("_JOINTS_B", 4, true, std::move(joints));
    add("_WEIGHTS_B", 4, false, std::move(weights));
  }
  {
    std::vector<float> v = perCorner(1);
    for (std::size_t c = 0; c < corners; ++c) v.push_back(float(mesh.triangles[c / 3][c % 3]));
    add("_COMMON_VERTEX", 1, false, std::move(v));
  }
  options.extras = {{"morph_version", 1.0},
                    {"common_vertices", double(mesh.positionA.size())},
                    {"common_triangles", double(mesh.triangles.size())}};
  const Quat q(placement.rotation);
  options.extras.insert(options.extras.end(), {{"b_scale", placement.scale},
                                               {"b_rotation_x", q.x()},
                                               {"b_rotation_y", q.y()},
                                               {"b_rotation_z", q.z()},
                                               {"b_rotation_w", q.w()},
                                               {"b_translation_x", placement.translation.x()},
                                               {"b_translation_y", placement.translation.y()},
                                               {"b_translation_z", placement.translation.z()}});
  options.attachments.emplace_back("b_glb", saveGlb(b));
  return saveGlb(out, options);
}

}  // namespace sm
