// Understanding joint names: what body part a rigger meant, and on which side.
//
// Names come from every rig convention in use (Blender "UpperArm.L", Mixamo "mixamorig:LeftUpLeg",
// 3ds Max "Bip01 L Thigh", Reallusion "CC_Base_L_Thigh", Khronos' fox "b_LeftUpperArm_09",
// Quaternius "FrontUpperLeg.L"). parseJointName reduces one to tokens, a side, a part and a
// front/hind qualifier. It never fails: an unknown name gives Part::Unknown.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sm {

enum class Side { None, Left, Right };

/// Body parts, with synonyms folded (see joint_names.cpp for the table). Parts marked "weak" are
/// names that different rigs use for different joints (Mixamo's "Leg" is the shin, the fox's
/// "Leg01" the thigh); they say "a limb" but not which joint of it.
enum class Part {
  Unknown,
  Root,      // root
  Hips,      // hip, hips, pelvis, body
  Spine,     // spine, torso, back, abdomen
  Chest,     // chest, upperchest, ribcage
  Neck,
  Head,
  Clavicle,  // shoulder, clavicle, collar (the limb's girdle joint)
  UpperArm,  // upperarm, humerus
  Arm,       // arm (weak)
  ForeArm,   // forearm, lowerarm, elbow
  Hand,      // hand, wrist, palm
  Thigh,     // thigh, upleg, femur
  UpperLeg,  // upperleg (weak: Quaternius' "BackUpperLeg" is the knee)
  Leg,       // leg (weak)
  LowerLeg,  // lowerleg (weak)
  Shin,      // shin, calf, knee
  Foot,      // foot, ankle, paw, hoof
  Toe,       // toe, toes
  Finger,    // finger, thumb, index, middle, ring, pinky
  Tail,
  Ear,
  Jaw,
  Eye,
  Horn,      // horn, antler
};

/// Front (fore) or hind (back, rear) limb, when the name says so.
enum class LimbEnd { None, Front, Hind };

struct JointName {
  std::vector<std::string> tokens;  // lower case, prefixes and numbers dropped
  Side side = Side::None;
  Part part = Part::Unknown;        // the last part token of the name
  LimbEnd limbEnd = LimbEnd::None;
  bool helper = false;              // ik, pole, target, ctrl, control, helper, nub, end
};

/// Splits a name into lower-case tokens: namespace prefixes ("mixamorig:", "Armature|") are
/// cut, then the name is split at non-alphanumerics, camelCase and letter/digit boundaries
/// ("IKBackLeg" -> ik back leg); pure numbers and rig prefixes (b, def, org, mch, bip, cc, base,
/// mixamorig, armature, jnt, joint, bone, bn) are dropped. Cost: linear in the name length.
std::vector<std::string> tokenizeJointName(std::string_view name);

/// Tokenizes and classifies a name. Names of the form "#<index>" (unnamed nodes) give nothing.
JointName parseJointName(std::string_view name);

/// True for parts that name one definite joint of a limb (not the weak ones).
bool isStrongLimbPart(Part part);

}  // namespace sm
