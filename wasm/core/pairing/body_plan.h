// The body plan of a skeleton: which joints are its pelvis, chest, neck, head and tail base, and
// which chains are its limbs (grouped hind to front, by side), found from topology and dress
// positions, with joint names as hints. suggestPairs matches two body plans.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"
#include "pairing/joint_names.h"

namespace sm {

/// What a limb group is. Body groups are ordered from the root: the first is Hind (a biped's
/// legs, a quadruped's hind legs), the last Front (arms, front legs), others Middle (the middle
/// legs of a many-legged creature). Head groups are appendages of the head and neck: ears, eyes,
/// horns. Loose chains are single joints beside longer limbs (IK feet parented to the root);
/// they are never paired.
enum class LimbKind { Hind, Middle, Front, Head, Loose };

struct Limb {
  LimbKind kind = LimbKind::Hind;
  int kindIndex = 0;          // among limbs of this kind and side, hind to front (Middle, Head)
  Side side = Side::None;     // Left/Right; None if the chain lies in the sagittal plane
  std::vector<int> chain;     // joints from the attachment's child to the first branch or leaf
  int girdle = -1;            // clavicle-like joint before `root`, -1 if none
  int root = -1;              // upper arm, thigh
  int mid = -1;               // elbow, knee
  int end = -1;               // hand, foot (ankle); -1 if the chain stops before it
};

struct BodyPlan {
  int root = -1;    // Skeleton::mainRoot()
  int pelvis = -1;  // where the hind limbs attach
  int chest = -1;   // where the front limbs attach
  int neck = -1;
  int head = -1;
  int tail = -1;    // first joint of the tail
  std::vector<int> spine;   // path from the root to the head
  std::vector<Limb> limbs;
  Vec3 up = Vec3::UnitY(), forward = Vec3::UnitZ(), left = Vec3::UnitX();  // unit, bind space
  std::vector<bool> relevant;  // per joint: in the main root's subtree and deforming (or above one)
};

/// Finds the body plan of a character's skeleton. Joints that do not deform the mesh and have no
/// deforming descendant (IK targets, pole targets, "_end" leaves) are ignored; if the character
/// has no skin weights at all, every joint counts. Deterministic. Cost: O(J²) for J joints.
///
/// Algorithm: the lateral axis is the principal direction of the differences between mirror
/// sibling subtrees (same size and height); a child of a sagittal ("center") joint whose subtree
/// centroid lies off the sagittal plane starts a limb chain, the others continue the center
/// line. The spine is the path of largest center subtrees from the root. Limbs are grouped by
/// their attachment's depth; the first group gives the up axis (attachment minus chain ends,
/// snapped to a coordinate axis within 40°), the head direction or the toes give forward, and
/// left = up × forward. Sides come from names when they have them, else from geometry. The
/// limb's root/mid/end are set from unambiguous names (hand, foot, forearm, thigh, ...) or else
/// as the two consecutive longest bones, skipping a short leading girdle bone.
BodyPlan findBodyPlan(const Character& character);

/// A human-readable summary (for tests and debugging).
std::string describeBodyPlan(const BodyPlan& plan, const Skeleton& skeleton);

}  // namespace sm
