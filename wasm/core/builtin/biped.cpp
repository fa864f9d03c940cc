// The built-in biped: a 21-joint humanoid, about 1.75 m tall, arms in an A pose.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "builtin/builtin.h"
#include "builtin/creature_builder.h"

namespace sm {

using builtin::CreatureSpec;
using builtin::JointSwing;
using builtin::Primitive;
using builtin::wave;

Character makeBiped() {
  CreatureSpec s;
  s.name = "biped";

  const int hips = s.addJoint("Hips", -1, 0, 0.98, 0);
  const int spine = s.addJoint("Spine", hips, Vec3(0, 1.10, 0));
  const int chest = s.addJoint("Chest", spine, Vec3(0, 1.28, 0));
  const int neck = s.addJoint("Neck", chest, Vec3(0, 1.49, 0));
  const int head = s.addJoint("Head", neck, Vec3(0, 1.58, 0.01));
  s.addEllipsoid(hips, Vec3(0, 0.97, 0), Vec3(0.16, 0.11, 0.11), 0);
  s.addEllipsoid(spine, Vec3(0, 1.13, 0.0), Vec3(0.14, 0.13, 0.10), 0.06);
  s.addEllipsoid(chest, Vec3(0, 1.32, 0.0), Vec3(0.17, 0.16, 0.11), 0.06);
  s.addCone(neck, Vec3(0, 1.44, 0), Vec3(0, 1.59, 0.01), 0.055, 0.048, 0.04);
  s.addEllipsoid(head, Vec3(0, 1.66, 0.02), Vec3(0.09, 0.11, 0.10), 0.03);
  s.addCone(head, Vec3(0, 1.65, 0.08), Vec3(0, 1.63, 0.115), 0.018, 0.014, 0.02);  // nose

  // Arms: down and out at 45 degrees, the forearm slightly forward.
  const Vec3 armDir = Vec3(std::sqrt(0.5), -std::sqrt(0.5), 0);
  int upperArm[2], foreArm[2], thigh[2], shin[2], foot[2], toe[2];
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;  // left = +x (facing +z)
    const char* suf = side == 0 ? ".L" : ".R";
    auto X = [&](Vec3 p) { p.x() *= sx; return p; };
    const Vec3 sh0(0.05, 1.42, 0), sh1(0.19, 1.43, 0);
    const Vec3 elbow = sh1 + 0.28 * armDir + Vec3(0, 0, -0.01);
    const Vec3 wrist = elbow + 0.26 * armDir + Vec3(0, 0, 0.04);
    const Vec3 tip = wrist + 0.17 * armDir + Vec3(0, 0, 0.02);
    const int shoulder = s.addJoint((std::string("Shoulder") + suf).c_str(), chest, X(sh0).x(), sh0.y(), sh0.z());
    upperArm[side] = s.addJoint((std::string("UpperArm") + suf).c_str(), shoulder, X(sh1).x(), sh1.y(), sh1.z());
    foreArm[side] = s.addJoint((std::string("Forearm") + suf).c_str(), upperArm[side], X(elbow).x(), elbow.y(), elbow.z());
    const int hand = s.addJoint((std::string("Hand") + suf).c_str(), foreArm[side], X(wrist).x(), wrist.y(), wrist.z());
    s.addCone(shoulder, X(sh0), X(sh1), 0.06, 0.06, 0.04);
    s.addCone(upperArm[side], X(sh1), X(elbow), 0.056, 0.042, 0.03);
    s.addCone(foreArm[side], X(elbow), X(wrist), 0.042, 0.031, 0.02);
    s.addCone(hand, X(wrist), X(tip), 0.033, 0.03, 0.02);

    const Vec3 hip(0.10, 0.93, 0), knee(0.125, 0.52, 0.015), ankle(0.14, 0.09, -0.01);
    const Vec3 heel(0.14, 0.045, -0.03), ball(0.14, 0.035, 0.12), toeTip(0.14, 0.03, 0.19);
    thigh[side] = s.addJoint((std::string("Thigh") + suf).c_str(), hips, X(hip).x(), hip.y(), hip.z());
    shin[side] = s.addJoint((std::string("Shin") + suf).c_str(), thigh[side], X(knee).x(), knee.y(), knee.z());
    foot[side] = s.addJoint((std::string("Foot") + suf).c_str(), shin[side], X(ankle).x(), ankle.y(), ankle.z());
    toe[side] = s.addJoint((std::string("Toe") + suf).c_str(), foot[side], X(ball).x(), ball.y(), ball.z());
    s.addCone(thigh[side], X(hip), X(knee), 0.08, 0.055, 0.04);
    s.addCone(shin[side], X(knee), X(ankle), 0.052, 0.036, 0.02);
    s.addCone(foot[side], X(heel), X(ball), 0.045, 0.035, 0.02);
    s.addCone(toe[side], X(ball), X(toeTip), 0.034, 0.026, 0.015);
  }

  s.gridStep = 0.014;
  s.targetEdge = 0.022;
  s.skin.falloff = 0.02;
  s.texture.base = Vec3(0.22, 0.42, 0.68);
  s.texture.belly = Vec3(0.36, 0.56, 0.80);  // undersides only slightly lighter
  s.texture.mark = Vec3(0.12, 0.22, 0.40);
  s.texture.pattern = builtin::CreatureTextureStyle::Pattern::Stripes;
  s.texture.bellyHeight = 0.0;
  s.texture.seed = 11;

  // Walk: alternating legs, counter-swinging arms, a little spine twist and a bob.
  // Rotation about +x by a positive angle swings a hanging limb backward.
  s.walk.duration = 1.1;
  auto& w = s.walk.swings;
  for (int side = 0; side < 2; ++side) {
    const double o = side == 0 ? 0.0 : 0.5;
    w.push_back({thigh[side], Vec3::UnitX(), [o](double p) { return -0.42 * wave(p, o); }});
    w.push_back({shin[side], Vec3::UnitX(), [o](double p) {
                   return 0.08 + 0.75 * std::pow(std::max(0.0, wave(p, o + 0.2)), 1.5);
                 }});
    w.push_back({foot[side], Vec3::UnitX(), [o](double p) { return -0.18 * wave(p, o + 0.1); }});
    w.push_back({toe[side], Vec3::UnitX(), [o](double p) { return 0.15 * std::max(0.0, wave(p, o + 0.6)); }});
    w.push_back({upperArm[side], Vec3::UnitX(), [o](double p) { return 0.35 * wave(p, o); }});
    w.push_back({foreArm[side], Vec3::UnitX(), [o](double p) { return -0.25 + 0.15 * wave(p, o); }});
  }
  w.push_back({spine, Vec3::UnitY(), [](double p) { return 0.05 * wave(p, 0); }});
  w.push_back({chest, Vec3::UnitY(), [](double p) { return -0.08 * wave(p, 0); }});
  w.push_back({head, Vec3::UnitY(), [](double p) { return 0.03 * wave(p, 0); }});
  s.walk.bobJoint = hips;
  s.walk.bob = [](double p) { return Vec3(0.015 * wave(p, 0.25), -0.02 * std::cos(4 * std::numbers::pi * p), 0); };
  return builtin::buildCreature(s);
}

}  // namespace sm
