#include "io/spheres_glb.h"

#include <unordered_map>

#include "io/gltf_buffer_writer.h"

namespace sm {

std::vector<uint8_t> spheresGlb(const SphereParameterization& p, const Skeleton& skeleton) {
  std::vector<NamedSphere> named;
  for (const SegmentSphere& s : p.spheres) named.push_back({skeleton.jointName(s.joint), &s});
  return spheresGlb(named);
}

std::vector<uint8_t> spheresGlb(std::span<const NamedSphere> spheres) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "SphereMorph spheres";
  GltfBufferWriter writer(model);
  tinygltf::Scene scene;
  for (const NamedSphere& named : spheres) {
    const SegmentSphere& s = *named.sphere;
    std::vector<float> sphere, position;
    std::vector<uint32_t> indices;
    std::unordered_map<int, uint32_t> compact;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      if (s.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
      for (int v : s.triangles[t]) {
        auto [it, inserted] = compact.emplace(v, static_cast<uint32_t>(compact.size()));
        if (inserted)
          for (int k = 0; k < 3; ++k) {
            sphere.push_back(static_cast<float>(s.sphere[v][k]));
            position.push_back(static_cast<float>(s.position[v][k]));
          }
        indices.push_back(it->second);
      }
    }
    if (indices.empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = writer.accessor(sphere, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3,
                                                  TINYGLTF_TARGET_ARRAY_BUFFER, true);
    prim.attributes["_POSITION_3D"] = writer.accessor(position, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                                      3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    prim.indices = writer.accessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1,
                                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
    tinygltf::Mesh mesh;
    mesh.name = named.name;
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return writeGlbBytes(model, "spheres");
}

}  // namespace sm
