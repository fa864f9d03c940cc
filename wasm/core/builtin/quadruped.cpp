// The built-in quadruped: a 25-joint dog-like animal with a tail, about 1.1 m tall at the ears
// and 1.45 m from nose to tail tip.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "builtin/builtin.h"
#include "builtin/creature_builder.h"

namespace sm {

using builtin::CreatureSpec;
using builtin::Primitive;
using builtin::wave;

Character makeQuadruped() {
  CreatureSpec s;
  s.name = "quadruped";

  const int hips = s.addJoint("Hips", -1, Vec3(0, 0.70, -0.35));
  const int spine1 = s.addJoint("Spine1", hips, Vec3(0, 0.72, -0.15));
  const int spine2 = s.addJoint("Spine2", spine1, Vec3(0, 0.73, 0.05));
  const int chest = s.addJoint("Chest", spine2, Vec3(0, 0.72, 0.22));
  const int neck = s.addJoint("Neck", chest, Vec3(0, 0.80, 0.34));
  const int head = s.addJoint("Head", neck, Vec3(0, 0.93, 0.45));
  const int jaw = s.addJoint("Jaw", head, Vec3(0, 0.89, 0.49));
  s.addEllipsoid(hips, Vec3(0, 0.70, -0.33), Vec3(0.16, 0.16, 0.19), 0);
  s.addEllipsoid(spine1, Vec3(0, 0.71, -0.14), Vec3(0.16, 0.16, 0.16), 0.06);
  s.addEllipsoid(spine2, Vec3(0, 0.72, 0.05), Vec3(0.17, 0.175, 0.16), 0.06);
  s.addEllipsoid(chest, Vec3(0, 0.72, 0.21), Vec3(0.16, 0.19, 0.16), 0.06);
  s.addCone(neck, Vec3(0, 0.77, 0.30), Vec3(0, 0.91, 0.44), 0.10, 0.075, 0.05);
  s.addEllipsoid(head, Vec3(0, 0.95, 0.47), Vec3(0.09, 0.09, 0.105), 0.04);
  s.addCone(head, Vec3(0, 0.94, 0.52), Vec3(0, 0.92, 0.615), 0.055, 0.042, 0.04);  // snout
  s.addCone(jaw, Vec3(0, 0.89, 0.49), Vec3(0, 0.885, 0.60), 0.042, 0.032, 0.02);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const std::string suf = side == 0 ? ".L" : ".R";
    const int ear = s.addJoint("Ear" + suf, head, Vec3(sx * 0.05, 1.00, 0.44));
    s.addCone(ear, Vec3(sx * 0.05, 1.00, 0.44), Vec3(sx * 0.085, 1.08, 0.42), 0.035, 0.018, 0.02);
  }

  // Legs, front (on the chest) and hind (on the hips): upper leg, lower leg, foot (paw).
  int upper[2][2], lower[2][2], foot[2][2];  // [front=0 / hind=1][left=0 / right=1]
  for (int end = 0; end < 2; ++end)
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      auto X = [&](double x, double y, double z) { return Vec3(sx * x, y, z); };
      const std::string suf = side == 0 ? ".L" : ".R";
      const std::string pre = end == 0 ? "Front" : "Hind";
      const Vec3 top = end == 0 ? X(0.12, 0.64, 0.24) : X(0.12, 0.64, -0.36);
      const Vec3 mid = end == 0 ? X(0.13, 0.36, 0.21) : X(0.13, 0.40, -0.27);
      const Vec3 low = end == 0 ? X(0.13, 0.08, 0.24) : X(0.13, 0.15, -0.39);
      const Vec3 paw = end == 0 ? X(0.13, 0.04, 0.30) : X(0.13, 0.04, -0.33);
      upper[end][side] = s.addJoint(pre + "UpperLeg" + suf, end == 0 ? chest : hips, top);
      lower[end][side] = s.addJoint(pre + "LowerLeg" + suf, upper[end][side], mid);
      foot[end][side] = s.addJoint(pre + "Foot" + suf, lower[end][side], low);
      s.addCone(upper[end][side], top, mid, end == 0 ? 0.075 : 0.085, end == 0 ? 0.05 : 0.055, 0.05);
      s.addCone(lower[end][side], mid, low, end == 0 ? 0.045 : 0.05, end == 0 ? 0.036 : 0.034, 0.02);
      s.addCone(foot[end][side], low, paw, end == 0 ? 0.038 : 0.034, 0.042, 0.02);
    }

  // Tail: four joints, down and back.
  const Vec3 tailPts[5] = {Vec3(0, 0.74, -0.50), Vec3(0, 0.73, -0.60), Vec3(0, 0.68, -0.69),
                           Vec3(0, 0.60, -0.76), Vec3(0, 0.51, -0.80)};
  const double tailR[5] = {0.05, 0.04, 0.032, 0.025, 0.018};
  int tail[4];
  for (int i = 0; i < 4; ++i) {
    tail[i] = s.addJoint("Tail" + std::to_string(i + 1), i == 0 ? hips : tail[i - 1], tailPts[i]);
    s.addCone(tail[i], tailPts[i], tailPts[i + 1], tailR[i], tailR[i + 1], i == 0 ? 0.04 : 0.015);
  }

  s.gridStep = 0.014;
  s.targetEdge = 0.023;
  s.skin.falloff = 0.02;
  s.texture.base = Vec3(0.66, 0.45, 0.24);
  s.texture.belly = Vec3(0.93, 0.88, 0.74);
  s.texture.mark = Vec3(0.30, 0.18, 0.09);
  s.texture.pattern = builtin::CreatureTextureStyle::Pattern::Spots;
  s.texture.bellyHeight = 0.38;
  s.texture.seed = 23;

  // Four-beat walk: left hind, left fore, right hind, right fore a quarter cycle apart, so the
  // diagonal pairs (LF, RH) and (RF, LH) each move a quarter cycle apart, half a cycle from the
  // other pair. A positive angle about +x swings a hanging limb backward.
  s.walk.duration = 0.9;
  auto& w = s.walk.swings;
  const double phase[2][2] = {{0.25, 0.75}, {0.0, 0.5}};  // [front/hind][left/right]
  for (int end = 0; end < 2; ++end)
    for (int side = 0; side < 2; ++side) {
      const double o = phase[end][side];
      w.push_back({upper[end][side], Vec3::UnitX(), [o](double p) { return -0.32 * wave(p, o); }});
      const double flex = end == 0 ? 0.7 : 0.5;
      w.push_back({lower[end][side], Vec3::UnitX(), [o, flex](double p) {
                     return flex * std::pow(std::max(0.0, wave(p, o + 0.2)), 1.5);
                   }});
      w.push_back({foot[end][side], Vec3::UnitX(), [o](double p) {
                     return -0.35 * std::pow(std::max(0.0, wave(p, o + 0.15)), 1.5) + 0.1 * wave(p, o);
                   }});
    }
  w.push_back({spine1, Vec3::UnitY(), [](double p) { return 0.04 * wave(p, 0.0); }});
  w.push_back({spine2, Vec3::UnitY(), [](double p) { return -0.04 * wave(p, 0.0); }});
  w.push_back({neck, Vec3::UnitX(), [](double p) { return 0.05 * std::sin(4 * std::numbers::pi * p); }});
  w.push_back({jaw, Vec3::UnitX(), [](double p) { return 0.06 + 0.05 * wave(p, 0.0); }});
  for (int i = 0; i < 4; ++i)
    w.push_back({tail[i], Vec3::UnitY(), [i](double p) { return 0.12 * (1 + 0.3 * i) * wave(p, -0.08 * i); }});
  s.walk.bobJoint = hips;
  s.walk.bob = [](double p) { return Vec3(0, -0.012 * std::cos(4 * std::numbers::pi * p), 0); };
  return builtin::buildCreature(s);
}

}  // namespace sm
