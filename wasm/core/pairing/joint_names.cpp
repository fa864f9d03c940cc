#include "pairing/joint_names.h"

#include <algorithm>
#include <cctype>
#include <unordered_map>
#include <unordered_set>

namespace sm {
namespace {

bool isUpper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool isLower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool isAlnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

const std::unordered_set<std::string>& droppedTokens() {
  static const std::unordered_set<std::string> s = {
      "b", "def", "org", "mch", "bip", "cc", "base", "mixamorig", "armature", "jnt", "joint",
      "bone", "bn", "sk", "skel", "rig", "deform"};
  return s;
}

const std::unordered_set<std::string>& helperTokens() {
  static const std::unordered_set<std::string> s = {
      "ik", "pole", "target", "ctrl", "control", "helper", "nub", "end", "null", "locator",
      "socket", "prop", "weapon"};
  return s;
}

const std::unordered_map<std::string, Part>& partTokens() {
  static const std::unordered_map<std::string, Part> m = {
      {"root", Part::Root},         {"hip", Part::Hips},          {"hips", Part::Hips},
      {"pelvis", Part::Hips},       {"body", Part::Hips},         {"spine", Part::Spine},
      {"torso", Part::Spine},       {"back", Part::Spine},        {"abdomen", Part::Spine},
      {"chest", Part::Chest},       {"upperchest", Part::Chest},  {"ribcage", Part::Chest},
      {"neck", Part::Neck},         {"head", Part::Head},         {"shoulder", Part::Clavicle},
      {"clavicle", Part::Clavicle}, {"collar", Part::Clavicle},   {"upperarm", Part::UpperArm},
      {"humerus", Part::UpperArm},  {"arm", Part::Arm},           {"forearm", Part::ForeArm},
      {"lowerarm", Part::ForeArm},  {"elbow", Part::ForeArm},     {"hand", Part::Hand},
      {"wrist", Part::Hand},        {"palm", Part::Hand},         {"thigh", Part::Thigh},
      {"upleg", Part::Thigh},       {"femur", Part::Thigh},       {"upperleg", Part::UpperLeg},
      {"leg", Part::Leg},           {"lowerleg", Part::LowerLeg}, {"shin", Part::Shin},
      {"calf", Part::Shin},         {"knee", Part::Shin},         {"foot", Part::Foot},
      {"ankle", Part::Foot},        {"paw", Part::Foot},          {"hoof", Part::Foot},
      {"toe", Part::Toe},           {"toes", Part::Toe},          {"finger", Part::Finger},
      {"thumb", Part::Finger},      {"index", Part::Finger},      {"middle", Part::Finger},
      {"ring", Part::Finger},       {"pinky", Part::Finger},      {"tail", Part::Tail},
      {"ear", Part::Ear},           {"jaw", Part::Jaw},           {"eye", Part::Eye},
      {"horn", Part::Horn},         {"antler", Part::Horn}};
  return m;
}

bool isLimbToken(const std::string& t) {
  static const std::unordered_set<std::string> s = {
      "leg", "arm", "foot", "shoulder", "upperleg", "lowerleg", "upleg", "thigh", "shin", "calf",
      "knee", "paw", "hoof", "ankle", "toe", "toes", "hand", "upperarm", "forearm", "lowerarm",
      "elbow", "wrist", "hip", "clavicle", "collar"};
  return s.count(t) != 0;
}

}  // namespace

std::vector<std::string> tokenizeJointName(std::string_view name) {
  const size_t cut = name.find_last_of(":|");
  if (cut != std::string_view::npos) name = name.substr(cut + 1);
  std::vector<std::string> raw;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) raw.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (!isAlnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const char p = name[i - 1];  // the original character (cur is lower-cased)
      const bool digitBoundary = isDigit(p) != isDigit(c);
      const bool camel = isLower(p) && isUpper(c);
      // "IKBack": an upper-case run followed by Upper+lower splits before the last capital.
      const bool acronym = isUpper(p) && isUpper(c) && i + 1 < name.size() && isLower(name[i + 1]);
      if (digitBoundary || camel || acronym) flush();
    }
    cur.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  flush();

  std::vector<std::string> tokens;
  for (const std::string& t : raw) {
    if (std::all_of(t.begin(), t.end(), isDigit)) continue;
    if (droppedTokens().count(t)) continue;
    tokens.push_back(t);
  }
  return tokens;
}

JointName parseJointName(std::string_view name) {
  JointName out;
  if (!name.empty() && name[0] == '#') return out;
  out.tokens = tokenizeJointName(name);
  const std::vector<std::string>& t = out.tokens;
  for (size_t i = 0; i < t.size(); ++i) {
    const std::string& s = t[i];
    const std::string next = i + 1 < t.size() ? t[i + 1] : std::string();
    if (helperTokens().count(s)) out.helper = true;
    if (out.side == Side::None && (s == "l" || s == "left")) out.side = Side::Left;
    if (out.side == Side::None && (s == "r" || s == "right")) out.side = Side::Right;
    // Compounds of two tokens: "Upper Arm", "Fore Arm", "Up Leg", "Lower Leg", "Fore Leg".
    Part compound = Part::Unknown;
    if (next == "arm" && (s == "upper" || s == "up")) compound = Part::UpperArm;
    if (next == "arm" && (s == "fore" || s == "lower" || s == "low")) compound = Part::ForeArm;
    if (next == "leg" && s == "up") compound = Part::Thigh;
    if (next == "leg" && s == "upper") compound = Part::UpperLeg;
    if (next == "leg" && (s == "lower" || s == "low")) compound = Part::LowerLeg;
    if (compound != Part::Unknown) {
      out.part = compound;
      ++i;
      continue;
    }
    if (s == "front" || s == "fore") {
      out.limbEnd = LimbEnd::Front;
      continue;
    }
    if (s == "hind" || s == "rear" || (s == "back" && isLimbToken(next))) {
      out.limbEnd = LimbEnd::Hind;
      continue;
    }
    auto it = partTokens().find(s);
    if (it != partTokens().end()) out.part = it->second;
  }
  return out;
}

bool isStrongLimbPart(Part part) {
  switch (part) {
    case Part::Clavicle:
    case Part::UpperArm:
    case Part::ForeArm:
    case Part::Hand:
    case Part::Thigh:
    case Part::Shin:
    case Part::Foot:
      return true;
    default:
      return false;
  }
}

}  // namespace sm
