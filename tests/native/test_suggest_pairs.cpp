// suggestPairs, pairingToJson, pairingFromJson: synthetic skeletons of several body plans and
// naming conventions, then the real characters of ../shared/characters.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include "common/error.h"
#include "io/gltf_load.h"
#include "pairing/body_plan.h"
#include "pairing/joint_names.h"
#include "pairing/suggest_pairs.h"

namespace sm {
namespace {

// ---------------------------------------------------------------------------------------------
// Synthetic characters. Every joint carries a role tag ("head", "front.L.root", "hind.R.mid",
// "spine", ...) that the tests use to judge plausibility; the name depends on the convention.

struct Synthetic {
  Character c;
  std::vector<std::string> role;  // per joint

  int add(const std::string& name, int parent, Vec3 pos, const std::string& tag) {
    Node n;
    n.name = name;
    n.parent = parent >= 0 ? c.skeleton.joints[parent].node : -1;
    n.sourceIndex = static_cast<int>(c.skeleton.nodes.size());
    c.skeleton.nodes.push_back(n);
    Joint j;
    j.node = static_cast<int>(c.skeleton.nodes.size()) - 1;
    j.parent = parent;
    j.dressPose = Mat4::Identity();
    j.dressPose.topRightCorner<3, 1>() = pos;
    j.inverseBind = j.dressPose.inverse();
    c.skeleton.joints.push_back(j);
    role.push_back(tag);
    return static_cast<int>(c.skeleton.joints.size()) - 1;
  }
  int byRole(const std::string& tag) const {
    for (size_t j = 0; j < role.size(); ++j)
      if (role[j] == tag) return static_cast<int>(j);
    return -1;
  }
};

enum class Style { Blender, Mixamo, Unnamed };

/// A biped in bind space: Y-up, facing +Z, its left on +X, 1.8 units tall — or, for the unnamed
/// one, Z-up facing +X (left on +Y) at 100× the size, with the right side built first.
Synthetic makeBiped(Style style) {
  Synthetic s;
  const bool unnamed = style == Style::Unnamed;
  auto P = [&](double x, double y, double z) {
    return unnamed ? Vec3(100 * z, 100 * x, 100 * y) : Vec3(x, y, z);
  };
  auto N = [&](const std::string& blender, const std::string& mixamo) {
    return style == Style::Blender ? blender : style == Style::Mixamo ? "mixamorig:" + mixamo : "";
  };
  const int hips = s.add(N("hips", "Hips"), -1, P(0, 1.0, 0), "pelvis");
  const int spine = s.add(N("spine", "Spine"), hips, P(0, 1.15, 0), "spine");
  const int chest = s.add(N("spine.001", "Spine1"), spine, P(0, 1.35, 0), "chest");
  const int neck = s.add(N("neck", "Neck"), chest, P(0, 1.55, 0), "neck");
  const int head = s.add(N("head", "Head"), neck, P(0, 1.65, 0.02), "head");
  if (style == Style::Mixamo) s.add(N("", "HeadTop_End"), head, P(0, 1.85, 0.02), "headtop");
  for (int side : unnamed ? std::vector<int>{-1, 1} : std::vector<int>{1, -1}) {
    const std::string L = side > 0 ? "L" : "R";
    const std::string Left = side > 0 ? "Left" : "Right";
    const double x = side;
    const int sh = s.add(N("shoulder." + L, Left + "Shoulder"), chest, P(0.06 * x, 1.5, 0),
                         "front." + L + ".girdle");
    const int ua = s.add(N("upper_arm." + L, Left + "Arm"), sh, P(0.18 * x, 1.5, 0),
                         "front." + L + ".root");
    const int fa = s.add(N("forearm." + L, Left + "ForeArm"), ua, P(0.45 * x, 1.5, -0.02),
                         "front." + L + ".mid");
    const int ha = s.add(N("hand." + L, Left + "Hand"), fa, P(0.7 * x, 1.5, 0),
                         "front." + L + ".end");
    s.add(N("f_index.01." + L, Left + "HandIndex1"), ha, P(0.8 * x, 1.5, 0.03), "finger");
    s.add(N("thumb.01." + L, Left + "HandThumb1"), ha, P(0.75 * x, 1.5, 0.06), "finger");
    const int th = s.add(N("thigh." + L, Left + "UpLeg"), hips, P(0.1 * x, 0.95, 0),
                         "hind." + L + ".root");
    const int sn = s.add(N("shin." + L, Left + "Leg"), th, P(0.1 * x, 0.5, 0.03),
                         "hind." + L + ".mid");
    const int ft = s.add(N("foot." + L, Left + "Foot"), sn, P(0.1 * x, 0.08, 0),
                         "hind." + L + ".end");
    s.add(N("toe." + L, Left + "ToeBase"), ft, P(0.1 * x, 0.0, 0.12), "toe");
  }
  return s;
}

/// A quadruped with a tail and ears: Y-up, facing +Z; named in the style "L_FrontUpperLeg", or
/// unnamed.
Synthetic makeQuadruped(bool named) {
  Synthetic s;
  auto N = [&](const std::string& n) { return named ? n : std::string(); };
  const int root = s.add(N("root"), -1, Vec3(0, 0, 0), "root");
  const int pelvis = s.add(N("pelvis"), root, Vec3(0, 1.0, -0.5), "pelvis");
  const int sp1 = s.add(N("spine_01"), pelvis, Vec3(0, 1.02, 0), "spine");
  const int chest = s.add(N("spine_02"), sp1, Vec3(0, 1.02, 0.4), "chest");
  const int neck = s.add(N("neck_01"), chest, Vec3(0, 1.2, 0.6), "neck");
  const int head = s.add(N("head"), neck, Vec3(0, 1.4, 0.8), "head");
  const int t1 = s.add(N("tail_01"), pelvis, Vec3(0, 1.05, -0.6), "tail");
  s.add(N("tail_02"), t1, Vec3(0, 0.9, -0.8), "tailtip");
  for (int side : {1, -1}) {
    const std::string L = side > 0 ? "L" : "R";
    const double x = side;
    const int e1 = s.add(N("Ear." + L), head, Vec3(0.08 * x, 1.55, 0.8), "ear." + L);
    s.add(N("Ear_tip." + L), e1, Vec3(0.1 * x, 1.7, 0.8), "ear");
    const int fu = s.add(N(L + "_FrontUpperLeg"), chest, Vec3(0.15 * x, 0.9, 0.45),
                         "front." + L + ".root");
    const int fl = s.add(N(L + "_FrontLowerLeg"), fu, Vec3(0.15 * x, 0.5, 0.45),
                         "front." + L + ".mid");
    s.add(N(L + "_FrontFoot"), fl, Vec3(0.15 * x, 0.05, 0.45), "front." + L + ".end");
    const int hu = s.add(N(L + "_HindThigh"), pelvis, Vec3(0.15 * x, 0.9, -0.5),
                         "hind." + L + ".root");
    const int hs = s.add(N(L + "_HindShin"), hu, Vec3(0.15 * x, 0.55, -0.4), "hind." + L + ".mid");
    const int hf = s.add(N(L + "_HindFoot"), hs, Vec3(0.15 * x, 0.2, -0.6), "hind." + L + ".end");
    s.add(N(L + "_HindToe"), hf, Vec3(0.15 * x, 0.0, -0.55), "toe");
  }
  return s;
}

/// A six-legged creature: abdomen (root, hind legs) -> thorax (middle legs) -> prothorax (front
/// legs) -> head, Z-up, facing +Y (its left on -X), unnamed legs.
Synthetic makeHexapod() {
  Synthetic s;
  auto P = [](double x, double y, double z) { return Vec3(-x, z, y); };
  const int abd = s.add("abdomen", -1, P(0, 0.5, -0.4), "pelvis");
  const int tho = s.add("thorax", abd, P(0, 0.5, 0), "spine");
  const int pro = s.add("prothorax", tho, P(0, 0.5, 0.4), "chest");
  s.add("head", pro, P(0, 0.55, 0.7), "head");
  const int attach[3] = {abd, tho, pro};
  const char* kind[3] = {"hind", "middle", "front"};
  for (int k = 0; k < 3; ++k)
    for (int side : {1, -1}) {
      const std::string L = side > 0 ? "L" : "R";
      const double x = side, z = -0.4 + 0.4 * k;
      const std::string tag = std::string(kind[k]) + "." + L;
      const int a = s.add("", attach[k], P(0.1 * x, 0.5, z), tag + ".root");
      const int b = s.add("", a, P(0.45 * x, 0.75, z + 0.05), tag + ".mid");
      s.add("", b, P(0.6 * x, 0.0, z + 0.1), tag + ".end");
    }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Checks shared by every combination.

/// Each joint at most once; ancestry preserved both ways.
void expectValidPairing(const Pairing& p, const Skeleton& a, const Skeleton& b) {
  std::set<int> usedA, usedB;
  for (const auto& [ja, jb] : p.pairs) {
    EXPECT_TRUE(usedA.insert(ja).second) << a.jointName(ja) << " used twice";
    EXPECT_TRUE(usedB.insert(jb).second) << b.jointName(jb) << " used twice";
  }
  for (const auto& [ia, ib] : p.pairs)
    for (const auto& [ja, jb] : p.pairs)
      EXPECT_EQ(a.isAncestor(ia, ja), b.isAncestor(ib, jb))
          << "(" << a.jointName(ia) << ", " << b.jointName(ib) << ") and (" << a.jointName(ja)
          << ", " << b.jointName(jb) << ") break ancestry";
}

/// The region of a role tag: "front.L.root" -> "front", "head" -> "head".
std::string region(const std::string& tag) { return tag.substr(0, tag.find('.')); }
std::string sideOf(const std::string& tag) {
  const size_t d = tag.find('.');
  return d == std::string::npos ? "" : tag.substr(d + 1, 1);
}

/// Plausible: the root pair aside, both joints of a pair lie in the same region and side.
void expectPlausible(const Pairing& p, const Synthetic& a, const Synthetic& b) {
  for (size_t i = 1; i < p.pairs.size(); ++i) {
    const std::string& ra = a.role[p.pairs[i].first];
    const std::string& rb = b.role[p.pairs[i].second];
    EXPECT_EQ(region(ra), region(rb)) << ra << " paired with " << rb;
    EXPECT_EQ(sideOf(ra), sideOf(rb)) << ra << " paired with " << rb;
  }
}

bool hasPair(const Pairing& p, int ja, int jb) {
  for (const auto& pr : p.pairs)
    if (pr.first == ja && pr.second == jb) return true;
  return false;
}

std::string listPairs(const Pairing& p, const Skeleton& a, const Skeleton& b) {
  std::string s;
  for (const auto& [ja, jb] : p.pairs) s += "  " + a.jointName(ja) + " <-> " + b.jointName(jb) + "\n";
  return s;
}

/// Expects the joints with these tags in a and b to be paired.
void expectTagsPaired(const Pairing& p, const Synthetic& a, const Synthetic& b,
                      const std::string& tagA, const std::string& tagB) {
  const int ja = a.byRole(tagA), jb = b.byRole(tagB);
  ASSERT_GE(ja, 0) << tagA;
  ASSERT_GE(jb, 0) << tagB;
  EXPECT_TRUE(hasPair(p, ja, jb)) << tagA << " <-> " << tagB << " missing; pairs:\n"
                                  << listPairs(p, a.c.skeleton, b.c.skeleton);
}

// ---------------------------------------------------------------------------------------------

TEST(PairingJointNames, TokensSidesAndParts) {
  EXPECT_EQ(tokenizeJointName("mixamorig:LeftUpLeg"),
            (std::vector<std::string>{"left", "up", "leg"}));
  EXPECT_EQ(tokenizeJointName("b_LeftUpperArm_09"),
            (std::vector<std::string>{"left", "upper", "arm"}));
  EXPECT_EQ(tokenizeJointName("DEF-thigh.L.001"), (std::vector<std::string>{"thigh", "l"}));
  EXPECT_EQ(tokenizeJointName("IKBackLeg.L"),
            (std::vector<std::string>{"ik", "back", "leg", "l"}));
  EXPECT_EQ(tokenizeJointName("Bip01 R Calf"), (std::vector<std::string>{"r", "calf"}));

  struct Case {
    const char* name;
    Side side;
    Part part;
    LimbEnd limbEnd;
  };
  const Case cases[] = {
      {"UpperArm.L", Side::Left, Part::UpperArm, LimbEnd::None},
      {"Left_Arm", Side::Left, Part::Arm, LimbEnd::None},
      {"L_Thigh", Side::Left, Part::Thigh, LimbEnd::None},
      {"thigh_l", Side::Left, Part::Thigh, LimbEnd::None},
      {"mixamorig:LeftUpLeg", Side::Left, Part::Thigh, LimbEnd::None},
      {"mixamorig:RightForeArm", Side::Right, Part::ForeArm, LimbEnd::None},
      {"CC_Base_R_Clavicle", Side::Right, Part::Clavicle, LimbEnd::None},
      {"Armature_Hips", Side::None, Part::Hips, LimbEnd::None},
      {"FrontUpperLeg.R", Side::Right, Part::UpperLeg, LimbEnd::Front},
      {"BackShoulder.L", Side::Left, Part::Clavicle, LimbEnd::Hind},
      {"Back", Side::None, Part::Spine, LimbEnd::None},
      {"def_neck", Side::None, Part::Neck, LimbEnd::None},
      {"b_Tail01_012", Side::None, Part::Tail, LimbEnd::None},
      {"hoof.r", Side::Right, Part::Foot, LimbEnd::None},
      {"ForeLeg_L", Side::Left, Part::Leg, LimbEnd::Front},
      {"HindPaw.L", Side::Left, Part::Foot, LimbEnd::Hind},
      {"Ear2.L", Side::Left, Part::Ear, LimbEnd::None},
      {"#12", Side::None, Part::Unknown, LimbEnd::None},
  };
  for (const Case& c : cases) {
    const JointName n = parseJointName(c.name);
    EXPECT_EQ(n.side, c.side) << c.name;
    EXPECT_EQ(n.part, c.part) << c.name;
    EXPECT_EQ(n.limbEnd, c.limbEnd) << c.name;
  }
  EXPECT_TRUE(parseJointName("PoleTargetBack.L").helper);
  EXPECT_TRUE(parseJointName("mixamorig:HeadTop_End").helper);
  EXPECT_FALSE(parseJointName("mixamorig:Head").helper);
}

TEST(SuggestPairs, BodyPlanOfUnnamedBipedFindsItsFrame) {
  const Synthetic s = makeBiped(Style::Unnamed);
  const BodyPlan plan = findBodyPlan(s.c);
  SCOPED_TRACE(describeBodyPlan(plan, s.c.skeleton));
  EXPECT_TRUE(plan.up.isApprox(Vec3::UnitZ(), 1e-6));
  EXPECT_GT(plan.forward.x(), 0.9);
  EXPECT_GT(plan.left.y(), 0.9);
  EXPECT_EQ(plan.head, s.byRole("head"));
  EXPECT_EQ(plan.chest, s.byRole("chest"));
  EXPECT_EQ(plan.neck, s.byRole("neck"));
}

TEST(SuggestPairs, BlenderBipedWithMixamoBiped) {
  const Synthetic a = makeBiped(Style::Blender), b = makeBiped(Style::Mixamo);
  const Pairing p = suggestPairs(a.c, b.c);
  ASSERT_FALSE(p.pairs.empty());
  EXPECT_EQ(p.pairs[0], std::make_pair(a.c.skeleton.mainRoot(), b.c.skeleton.mainRoot()));
  for (const char* tag : {"head", "neck", "chest", "front.L.root", "front.L.mid", "front.L.end",
                          "front.R.root", "front.R.end", "hind.L.root", "hind.L.mid",
                          "hind.L.end", "hind.R.root", "hind.R.mid", "hind.R.end"})
    expectTagsPaired(p, a, b, tag, tag);
}

TEST(SuggestPairs, UnnamedBipedMatchesByTopologyAndPositions) {
  const Synthetic a = makeBiped(Style::Blender), b = makeBiped(Style::Unnamed);
  const Pairing p = suggestPairs(a.c, b.c);
  for (const char* tag : {"head", "neck", "chest", "front.L.root", "front.L.mid", "front.L.end",
                          "front.R.root", "front.R.mid", "front.R.end", "hind.L.root",
                          "hind.L.end", "hind.R.root", "hind.R.end"})
    expectTagsPaired(p, a, b, tag, tag);
}

TEST(SuggestPairs, BipedArmsPairWithFrontLegsLegsWithHindLegs) {
  const Synthetic a = makeBiped(Style::Mixamo), b = makeQuadruped(true);
  const Pairing p = suggestPairs(a.c, b.c);
  for (const char* tag : {"head", "neck", "chest", "front.L.root", "front.L.mid", "front.L.end",
                          "front.R.root", "hind.L.root", "hind.L.mid", "hind.L.end",
                          "hind.R.root"})
    expectTagsPaired(p, a, b, tag, tag);
  // The biped's root is its pelvis, the quadruped's pelvis is below its root: one root pair.
  EXPECT_EQ(p.pairs[0], std::make_pair(a.byRole("pelvis"), b.byRole("root")));
}

TEST(SuggestPairs, QuadrupedTailsAndEarsPair) {
  const Synthetic a = makeQuadruped(true), b = makeQuadruped(false);
  const Pairing p = suggestPairs(a.c, b.c);
  for (const char* tag : {"pelvis", "chest", "neck", "head", "tail", "ear.L", "ear.R",
                          "front.L.root", "front.R.end", "hind.L.root", "hind.R.mid"})
    expectTagsPaired(p, a, b, tag, tag);
}

TEST(SuggestPairs, HexapodMiddleLegsStayUnpaired) {
  const Synthetic a = makeHexapod(), b = makeBiped(Style::Blender);
  const Pairing p = suggestPairs(a.c, b.c);
  for (const char* tag : {"head", "front.L.root", "front.L.end", "front.R.root", "hind.L.root",
                          "hind.L.mid", "hind.R.end"})
    expectTagsPaired(p, a, b, tag, tag);
  for (const auto& [ja, jb] : p.pairs) EXPECT_NE(region(a.role[ja]), "middle");
  const Pairing self = suggestPairs(a.c, makeHexapod().c);
  for (const char* tag : {"middle.L.root", "middle.R.mid", "front.L.end", "hind.R.root"})
    expectTagsPaired(self, a, a, tag, tag);
}

TEST(SuggestPairs, EveryCombinationIsValidPlausibleAndDeterministic) {
  std::vector<std::pair<std::string, Synthetic>> all;
  all.emplace_back("blender biped", makeBiped(Style::Blender));
  all.emplace_back("mixamo biped", makeBiped(Style::Mixamo));
  all.emplace_back("unnamed biped", makeBiped(Style::Unnamed));
  all.emplace_back("quadruped", makeQuadruped(true));
  all.emplace_back("unnamed quadruped", makeQuadruped(false));
  all.emplace_back("hexapod", makeHexapod());
  for (const auto& [na, a] : all)
    for (const auto& [nb, b] : all) {
      SCOPED_TRACE(na + " / " + nb);
      const Pairing p = suggestPairs(a.c, b.c);
      ASSERT_FALSE(p.pairs.empty());
      EXPECT_EQ(p.pairs[0], std::make_pair(a.c.skeleton.mainRoot(), b.c.skeleton.mainRoot()));
      EXPECT_GE(p.pairs.size(), 5u);
      expectValidPairing(p, a.c.skeleton, b.c.skeleton);
      expectPlausible(p, a, b);
      for (size_t i = 2; i < p.pairs.size(); ++i)
        EXPECT_LT(p.pairs[i - 1].first, p.pairs[i].first);
      EXPECT_EQ(suggestPairs(a.c, b.c).pairs, p.pairs);
    }
}

// ---------------------------------------------------------------------------------------------
// JSON

TEST(PairingJson, RoundTrip) {
  const Synthetic a = makeBiped(Style::Blender), b = makeBiped(Style::Unnamed);
  const Pairing p = suggestPairs(a.c, b.c);
  const nlohmann::json j = pairingToJson(p, a.c.skeleton, b.c.skeleton);
  ASSERT_TRUE(j.contains("pairs"));
  EXPECT_EQ(j["pairs"].size(), p.pairs.size());
  EXPECT_EQ(j["pairs"][0][0], "hips");
  EXPECT_EQ(j["pairs"][0][1], "#0");
  EXPECT_EQ(pairingFromJson(nlohmann::json::parse(j.dump()), a.c.skeleton, b.c.skeleton).pairs,
            p.pairs);
}

void expectInputError(const nlohmann::json& j, const Skeleton& a, const Skeleton& b,
                      const std::string& fragment) {
  try {
    pairingFromJson(j, a, b);
    ADD_FAILURE() << "no error for " << j.dump();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message '" << e.what() << "' lacks '" << fragment << "'";
  }
}

TEST(PairingJson, ErrorsNameTheEntryAndTheProblem) {
  const Synthetic a = makeBiped(Style::Blender), b = makeBiped(Style::Mixamo);
  const Skeleton &sa = a.c.skeleton, &sb = b.c.skeleton;
  using nlohmann::json;
  expectInputError(json::array(), sa, sb, "\"pairs\"");
  expectInputError(json{{"pair", json::array()}}, sa, sb, "\"pairs\"");
  expectInputError(json{{"pairs", 3}}, sa, sb, "\"pairs\"");
  expectInputError(json::parse(R"({"pairs": [["hips", "mixamorig:Hips"], "head"]})"), sa, sb,
                   "pair 1: expected an array of two joint names");
  expectInputError(json::parse(R"({"pairs": [["hips"]]})"), sa, sb, "pair 0: expected");
  expectInputError(json::parse(R"({"pairs": [["hips", 3]]})"), sa, sb, "pair 0: expected");
  expectInputError(json::parse(R"({"pairs": [["hips", "mixamorig:Hips", "x"]]})"), sa, sb,
                   "pair 0: expected");
  expectInputError(json::parse(R"({"pairs": [["hips", "mixamorig:Hips"], ["head", "mixamorig:Head"],
                               ["neck", "mixamorig:Neck"], ["Foo", "mixamorig:Spine"]]})"),
                   sa, sb, "pair 3: 'Foo' is not a joint of A");
  expectInputError(json::parse(R"({"pairs": [["hips", "Hips"]]})"), sa, sb,
                   "pair 0: 'Hips' is not a joint of B");
  expectInputError(json::parse(R"({"pairs": [["hips", "mixamorig:Hips"], ["hips", "mixamorig:Spine"]]})"),
                   sa, sb, "pair (hips, mixamorig:Spine): hips of A is used twice, also in pair (hips, mixamorig:Hips)");
  expectInputError(json::parse(R"({"pairs": [["hips", "mixamorig:Hips"], ["spine", "mixamorig:Hips"]]})"),
                   sa, sb, "pair (spine, mixamorig:Hips): mixamorig:Hips of B is used twice, also in pair (hips, mixamorig:Hips)");
  // Ancestry is a later stage's check: a crossed pairing parses.
  EXPECT_EQ(pairingFromJson(json::parse(R"({"pairs": [["head", "mixamorig:Hips"], ["hips", "mixamorig:Head"]]})"),
                            sa, sb).pairs.size(), 2u);
  EXPECT_TRUE(pairingFromJson(json{{"pairs", json::array()}}, sa, sb).pairs.empty());
}

// ---------------------------------------------------------------------------------------------
// Real characters

std::filesystem::path charactersDir() { return SM_CHARACTERS_DIR; }

class RealPairs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::is_directory(charactersDir()))
      GTEST_SKIP() << "SM_CHARACTERS_DIR " << charactersDir() << " does not exist";
  }
  static const Character& load(const std::string& file) {
    static std::map<std::string, Character> cache;
    auto it = cache.find(file);
    if (it == cache.end())
      it = cache.emplace(file, loadGltfFile((charactersDir() / file).string())).first;
    return it->second;
  }
  /// Suggests, checks the general invariants, prints the pairs; returns them by name.
  static std::map<std::string, std::string> pairsOf(const std::string& fa, const std::string& fb) {
    const Character& a = load(fa);
    const Character& b = load(fb);
    const Pairing p = suggestPairs(a, b);
    std::cout << fa << " <-> " << fb << " (" << p.pairs.size() << " pairs)\n"
              << listPairs(p, a.skeleton, b.skeleton);
    EXPECT_FALSE(p.pairs.empty());
    if (p.pairs.empty()) return {};
    EXPECT_EQ(p.pairs[0], std::make_pair(a.skeleton.mainRoot(), b.skeleton.mainRoot()));
    EXPECT_GE(p.pairs.size(), 5u);
    expectValidPairing(p, a.skeleton, b.skeleton);
    EXPECT_EQ(pairingFromJson(pairingToJson(p, a.skeleton, b.skeleton), a.skeleton, b.skeleton)
                  .pairs,
              p.pairs);
    std::map<std::string, std::string> byName;
    for (const auto& [ja, jb] : p.pairs) byName[a.skeleton.jointName(ja)] = b.skeleton.jointName(jb);
    return byName;
  }
};

void expectNamed(const std::map<std::string, std::string>& m, const std::string& a,
                 const std::string& b) {
  auto it = m.find(a);
  EXPECT_TRUE(it != m.end() && it->second == b)
      << a << " should pair with " << b << ", got " << (it == m.end() ? "nothing" : it->second);
}

TEST_F(RealPairs, FoxHusky) {
  const auto m = pairsOf("fox.glb", "husky.glb");
  expectNamed(m, "b_Head_05", "Head");
  expectNamed(m, "b_Neck_04", "Neck1");
  expectNamed(m, "b_Tail01_012", "Tail1");
  expectNamed(m, "b_LeftUpperArm_09", "FrontUpperLeg.L");
  expectNamed(m, "b_RightForeArm_07", "FrontLowerLeg.R");
  expectNamed(m, "b_LeftLeg01_015", "BackLeg.L");
  expectNamed(m, "b_RightLeg02_020", "BackUpperLeg.R");
  expectNamed(m, "b_LeftFoot01_017", "BackLowerLeg.L");
}

TEST_F(RealPairs, HorseDeer) {
  const auto m = pairsOf("horse.glb", "deer.glb");
  for (const char* j : {"Back", "Torso2", "Neck1", "Head", "Tail1", "Ear1.L", "Ear1.R",
                        "FrontUpperLeg.L", "FrontLowerLeg.R", "BackLeg.L", "BackUpperLeg.R",
                        "BackLowerLeg.L"})
    expectNamed(m, j, j);
}

TEST_F(RealPairs, AlpacaHorse) {
  const auto m = pairsOf("alpaca.glb", "horse.glb");
  for (const char* j : {"Back", "Torso2", "Neck1", "Head", "Tail1", "FrontUpperLeg.L",
                        "FrontLowerLeg.L", "BackLeg.R", "BackLowerLeg.R"})
    expectNamed(m, j, j);
}

TEST_F(RealPairs, FoxCesiumMan) {
  // cesium_man has no joint names: its joints are "#<node index>"; it is Z-up, facing +X, its
  // left on +Y (#16-#18 the left arm, #7-#10 the left leg).
  const auto m = pairsOf("fox.glb", "cesium_man.glb");
  expectNamed(m, "b_Head_05", "#20");
  expectNamed(m, "b_Neck_04", "#19");
  expectNamed(m, "b_Spine02_03", "#12");
  expectNamed(m, "b_LeftUpperArm_09", "#16");
  expectNamed(m, "b_LeftForeArm_010", "#17");
  expectNamed(m, "b_LeftHand_011", "#18");
  expectNamed(m, "b_RightUpperArm_06", "#13");
  expectNamed(m, "b_RightHand_08", "#15");
  expectNamed(m, "b_LeftLeg01_015", "#7");
  expectNamed(m, "b_LeftLeg02_016", "#8");
  expectNamed(m, "b_LeftFoot01_017", "#9");
  expectNamed(m, "b_RightLeg01_019", "#3");
  expectNamed(m, "b_RightFoot01_021", "#5");
}

}  // namespace
}  // namespace sm

namespace sm {
namespace {

const char* const kAllCharacters[] = {
    "fox.glb",       "cesium_man.glb", "robot_expressive.glb", "horse.glb", "deer.glb",
    "alpaca.glb",    "husky.glb",      "stag.glb",             "spider.glb", "crab.glb",
    "squidle.glb",   "barbarian.glb",  "kenney_mini_male.glb"};

TEST_F(RealPairs, EveryPairOfCharactersIsValid) {
  for (const char* f : kAllCharacters) {
    if (!std::filesystem::exists(charactersDir() / f)) continue;
    std::cout << f << ": " << describeBodyPlan(findBodyPlan(load(f)), load(f).skeleton);
  }
  for (const char* fa : kAllCharacters)
    for (const char* fb : kAllCharacters) {
      if (!std::filesystem::exists(charactersDir() / fa) ||
          !std::filesystem::exists(charactersDir() / fb))
        continue;
      SCOPED_TRACE(std::string(fa) + " / " + fb);
      const Character& a = load(fa);
      const Character& b = load(fb);
      const Pairing p = suggestPairs(a, b);
      ASSERT_FALSE(p.pairs.empty());
      EXPECT_EQ(p.pairs[0], std::make_pair(a.skeleton.mainRoot(), b.skeleton.mainRoot()));
      expectValidPairing(p, a.skeleton, b.skeleton);
    }
}

}  // namespace
}  // namespace sm
