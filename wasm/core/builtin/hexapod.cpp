// The built-in hexapod: an insect-like creature with head, thorax and abdomen and six
// three-joint legs (coxa, femur, tibia), about 0.5 m tall and 1.25 m wide.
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

Character makeHexapod() {
  CreatureSpec s;
  s.name = "hexapod";

  const int body = s.addJoint("Body", -1, Vec3(0, 0.30, 0));  // the thorax
  const int head = s.addJoint("Head", body, Vec3(0, 0.31, 0.17));
  const int abdomen = s.addJoint("Abdomen", body, Vec3(0, 0.31, -0.17));
  s.addEllipsoid(body, Vec3(0, 0.30, 0), Vec3(0.12, 0.085, 0.18), 0);
  s.addEllipsoid(head, Vec3(0, 0.32, 0.24), Vec3(0.075, 0.07, 0.075), 0.04);
  s.addCone(abdomen, Vec3(0, 0.30, -0.15), Vec3(0, 0.32, -0.22), 0.05, 0.06, 0.03);  // waist
  s.addEllipsoid(abdomen, Vec3(0, 0.34, -0.38), Vec3(0.13, 0.10, 0.19), 0.04);

  // Legs: attached along the thorax, pointing forward, sideways and backward.
  const char* pairName[3] = {"Front", "Middle", "Hind"};
  const double attachZ[3] = {0.12, 0.0, -0.12};
  const double angle[3] = {40 * std::numbers::pi / 180, 0, -38 * std::numbers::pi / 180};
  int coxa[3][2], femur[3][2], tibia[3][2];  // [pair][left/right]
  for (int pair = 0; pair < 3; ++pair)
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      const std::string suf = side == 0 ? ".L" : ".R";
      const Vec3 d(sx * std::cos(angle[pair]), 0, std::sin(angle[pair]));  // outward, level
      const Vec3 p0(sx * 0.07, 0.30, attachZ[pair]);
      const Vec3 p1 = p0 + 0.08 * d + Vec3(0, 0.02, 0);
      const Vec3 p2 = p1 + 0.22 * d + Vec3(0, 0.17, 0);
      const Vec3 p3 = p2 + 0.26 * d + Vec3(0, -0.47, 0);
      const std::string pre = pairName[pair];
      coxa[pair][side] = s.addJoint(pre + "Coxa" + suf, body, p0);
      femur[pair][side] = s.addJoint(pre + "Femur" + suf, coxa[pair][side], p1);
      tibia[pair][side] = s.addJoint(pre + "Tibia" + suf, femur[pair][side], p2);
      s.addCone(coxa[pair][side], p0, p1, 0.04, 0.035, 0.02);
      s.addCone(femur[pair][side], p1, p2, 0.033, 0.027, 0.015);
      s.addCone(tibia[pair][side], p2, p3, 0.025, 0.016, 0.012);
    }

  s.gridStep = 0.0095;
  s.targetEdge = 0.0175;
  s.skin.falloff = 0.012;
  s.texture.base = Vec3(0.20, 0.42, 0.20);
  s.texture.belly = Vec3(0.85, 0.80, 0.35);
  s.texture.mark = Vec3(0.06, 0.10, 0.05);
  s.texture.pattern = builtin::CreatureTextureStyle::Pattern::Stripes;
  s.texture.bellyHeight = 0.18;
  s.texture.seed = 37;

  // Alternating tripod gait: (front L, middle R, hind L) and (front R, middle L, hind R) half a
  // cycle apart. The coxa sweeps the leg about +y; femur and tibia lift it during the swing, about
  // the level axis d x up (positive lifts the outer end).
  s.walk.duration = 0.8;
  auto& w = s.walk.swings;
  for (int pair = 0; pair < 3; ++pair)
    for (int side = 0; side < 2; ++side) {
      const double o = ((pair + side) % 2 == 0) ? 0.0 : 0.5;
      const double sx = side == 0 ? 1.0 : -1.0;
      const Vec3 d(sx * std::cos(angle[pair]), 0, std::sin(angle[pair]));
      const Vec3 liftAxis = d.cross(Vec3::UnitY()).normalized();
      // Forward sweep: -angle about +y for a left leg, +angle for a right leg.
      w.push_back({coxa[pair][side], Vec3::UnitY(), [o, sx](double p) { return -sx * 0.3 * wave(p, o); }});
      w.push_back({femur[pair][side], liftAxis, [o](double p) {
                     return 0.35 * std::pow(std::max(0.0, wave(p, o + 0.25)), 1.5);
                   }});
      w.push_back({tibia[pair][side], liftAxis, [o](double p) {
                     return -0.2 * std::pow(std::max(0.0, wave(p, o + 0.25)), 1.5);
                   }});
    }
  w.push_back({abdomen, Vec3::UnitY(), [](double p) { return 0.05 * wave(p, 0.1); }});
  w.push_back({head, Vec3::UnitY(), [](double p) { return -0.04 * wave(p, 0.0); }});
  s.walk.bobJoint = body;
  s.walk.bob = [](double p) { return Vec3(0, -0.008 * std::cos(4 * std::numbers::pi * p), 0); };
  return builtin::buildCreature(s);
}

}  // namespace sm
