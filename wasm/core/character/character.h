// Character: one rigged, skinned, animated character as every stage sees it.
//
// The mesh is welded (one vertex per position); attributes that may differ across a seam (normal,
// UV) live on triangle corners ("wedges"), the material on the triangle. Positions are in the
// character's bind space: the space in which the inverse bind matrices take a vertex to its
// joint, i.e. the skinned primitives' stored positions (glTF skinning ignores the mesh node's
// own transform: a vertex is drawn at sum w * jointWorld * IBM * v, in three.js too).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/math.h"

namespace sm {

/// A node of the source file's hierarchy that the character keeps: every joint, every ancestor
/// of a joint, and every node that carries an accessory.
struct Node {
  std::string name;     // as in the file; may be empty
  int parent = -1;      // index into Skeleton::nodes, -1 for a scene root
  Transform rest;       // local transform as stored in the file (its default pose)
  int sourceIndex = -1; // glTF node index in the source file, -1 for nodes we made
};

/// A skinning joint.
struct Joint {
  int node = -1;                        // index into Skeleton::nodes
  int parent = -1;                      // nearest ancestor joint (index into joints), -1 = root
  Mat4 inverseBind = Mat4::Identity();  // glTF inverse bind matrix, bind space -> joint space
  Mat4 dressPose = Mat4::Identity();    // M_j,d = inverse(inverseBind): the joint frame in bind space
};

struct Skeleton {
  std::vector<Node> nodes;
  std::vector<Joint> joints;

  /// The pairing name of joint j: its node name, or "#<source node index>" when it has none
  /// (as in cesium_man.glb). Unique names are not guaranteed by glTF; see jointByName.
  std::string jointName(int j) const;
  /// The joint with this pairing name, or -1.
  int jointByName(const std::string& name) const;
  /// Joints without a parent joint, in joint order.
  std::vector<int> roots() const;
  /// Children of every joint (index lists, in joint order).
  std::vector<std::vector<int>> children() const;
  /// The root joint with the most descendants (the skeleton's main root).
  int mainRoot() const;
  /// Bind-space position of joint j (translation of its dress pose).
  Vec3 dressPosition(int j) const { return dressPose(j).topRightCorner<3, 1>(); }
  const Mat4& dressPose(int j) const { return joints[j].dressPose; }
  /// True if a is a proper ancestor of b (both joint indices).
  bool isAncestor(int a, int b) const;
};

/// A welded triangle mesh with corner attributes.
struct Mesh {
  std::vector<Vec3> positions;                // per vertex, bind space
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<int> triangleMaterial;          // per triangle, index into Character::materials
  std::vector<Vec3f> cornerNormals;           // 3 per triangle (corner 3t+k); empty if none
  std::vector<Vec2f> cornerUVs;               // 3 per triangle, TEXCOORD_0; empty if none
  std::vector<Vec4f> cornerColors;            // 3 per triangle, COLOR_0 (linear RGBA); empty if none

  int vertexCount() const { return static_cast<int>(positions.size()); }
  int triangleCount() const { return static_cast<int>(triangles.size()); }
  bool hasNormals() const { return !cornerNormals.empty(); }
  bool hasUVs() const { return !cornerUVs.empty(); }
  bool hasColors() const { return !cornerColors.empty(); }
};

/// Skin weights of every vertex, all influences kept, normalized to sum 1 (compressed rows).
struct SkinWeights {
  std::vector<int> offsets{0};  // vertex v's influences are [offsets[v], offsets[v+1])
  std::vector<int> joints;      // joint indices, sorted by decreasing weight within a vertex
  std::vector<float> weights;

  int influenceCount(int v) const { return offsets[v + 1] - offsets[v]; }
  /// Weight of joint j at vertex v (0 if j does not influence v).
  float weight(int v, int j) const;
};

/// Appends a row for a new vertex: (1 − s)·row(a) + s·row(b), sorted by decreasing weight (ties
/// by joint). For vertices made on the edge (a, b) by cuts and splits.
void appendBlendedSkinRow(SkinWeights& skin, int a, int b, double s);

struct Image {
  std::string name;
  std::string mimeType;        // image/png or image/jpeg
  std::vector<uint8_t> bytes;  // the encoded file, untouched
};

struct Texture {
  int image = -1;
  int magFilter = -1, minFilter = -1;  // glTF sampler enums, -1 = unset
  int wrapS = 10497, wrapT = 10497;    // REPEAT
};

struct Material {
  std::string name;
  Vec4 baseColorFactor = Vec4::Ones();
  int baseColorTexture = -1;  // index into Character::textures
  double metallicFactor = 1.0;
  double roughnessFactor = 1.0;
  Vec3 emissiveFactor = Vec3::Zero();
  std::string alphaMode = "OPAQUE";
  double alphaCutoff = 0.5;
  bool doubleSided = false;
  bool unlit = false;  // KHR_materials_unlit
};

enum class ChannelPath { Translation, Rotation, Scale };
enum class Interpolation { Linear, Step, CubicSpline };

/// One animated property of one node.
struct Channel {
  int node = -1;  // index into Skeleton::nodes
  ChannelPath path = ChannelPath::Translation;
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> times;   // seconds, increasing
  std::vector<float> values;  // 3 (T, S) or 4 (R, xyzw) per key; ×3 for CubicSpline (in, value, out)

  int components() const { return path == ChannelPath::Rotation ? 4 : 3; }
};

/// An animation clip: one motion. Several glTF animations that only together make one motion
/// (unnamed, on disjoint nodes, as in cesium_man.glb) are grouped into one clip.
struct Clip {
  std::string name;
  double duration = 0;  // seconds: the last key time over all channels
  std::vector<Channel> channels;
  std::vector<int> sourceAnimations;  // glTF animation indices grouped into this clip
};

/// An unskinned mesh that moves rigidly with a node (a hat, a sword, a robot's rigid part).
struct Accessory {
  std::string name;
  int node = -1;   // index into Skeleton::nodes of the node carrying the mesh
  int joint = -1;  // nearest joint at or above that node, -1 if none
  Mesh mesh;       // positions in the node's local space
};

/// What the loader did to the input, for reporting.
struct LoadReport {
  int sourceVertices = 0;            // POSITION counts summed over the skinned primitives
  int sourceTriangles = 0;           // triangles before dropping
  int primitives = 0;                // skinned primitives merged into the mesh
  int skins = 0;
  int seamVerticesMerged = 0;        // stored vertices welded into another one
  int weightConflicts = 0;           // welded vertices whose copies had different weights
  double maxWeightConflict = 0;      // largest L1 difference among those copies
  int degenerateTrianglesDropped = 0;  // two corners on one welded vertex (skinned mesh)
  int accessoryTrianglesDropped = 0;   // the same, in accessories
  int duplicateTriangles = 0;          // same three vertices as an earlier triangle (kept:
                                       // removing them is the prepare stage's decision)
  int weightConflictPairs = 0;       // pairs of coincident stored vertices with different weights
  int animationsGrouped = 0;         // glTF animations merged into a clip of another
  std::vector<std::string> warnings; // things dropped or changed (morph targets, ...)
};

class Character {
 public:
  Character() = default;
  Character(Character&&) = default;
  Character& operator=(Character&&) = default;
  Character(const Character&) = delete;  // large: copy explicitly with copy()
  Character& operator=(const Character&) = delete;
  Character copy() const;

  std::string name;
  Mesh mesh;
  SkinWeights skin;
  Skeleton skeleton;
  std::vector<Clip> clips;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Image> images;
  std::vector<Accessory> accessories;
  LoadReport report;
};

}  // namespace sm
