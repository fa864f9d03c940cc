#include "pairing/suggest_pairs.h"

#include <algorithm>
#include <map>

#include "common/error.h"
#include "pairing/body_plan.h"

namespace sm {
namespace {

/// The major joints of a body plan under role keys, in the order pairs are proposed: the head
/// and spine first, then the front and hind limbs (root, middle, end), the tail, middle limbs,
/// then head appendages.
std::vector<std::pair<std::string, int>> majorJoints(const BodyPlan& plan) {
  std::vector<std::pair<std::string, int>> roles;
  auto add = [&](const std::string& key, int j) {
    if (j >= 0) roles.emplace_back(key, j);
  };
  add("head", plan.head);
  add("pelvis", plan.pelvis);
  add("chest", plan.chest);
  add("neck", plan.neck);
  auto limbKey = [](const Limb& l) {
    static const char* kinds[] = {"hind", "middle", "front", "head", "loose"};
    return std::string(kinds[static_cast<int>(l.kind)]) + std::to_string(l.kindIndex) +
           (l.side == Side::Left ? ".L" : l.side == Side::Right ? ".R" : ".C");
  };
  for (LimbKind kind : {LimbKind::Front, LimbKind::Hind})
    for (const Limb& l : plan.limbs)
      if (l.kind == kind) {
        add(limbKey(l) + ".root", l.root);
        add(limbKey(l) + ".mid", l.mid);
        add(limbKey(l) + ".end", l.end);
      }
  add("tail", plan.tail);
  for (const Limb& l : plan.limbs)
    if (l.kind == LimbKind::Middle) {
      add(limbKey(l) + ".root", l.root);
      add(limbKey(l) + ".mid", l.mid);
      add(limbKey(l) + ".end", l.end);
    }
  for (const Limb& l : plan.limbs)
    if (l.kind == LimbKind::Head) add(limbKey(l) + ".root", l.chain.front());
  return roles;
}

/// True if adding (ja, jb) keeps ancestry both ways with every accepted pair and uses no joint
/// twice.
bool keepsAncestry(const Pairing& p, int ja, int jb, const Skeleton& a, const Skeleton& b) {
  for (const auto& [xa, xb] : p.pairs) {
    if (xa == ja || xb == jb) return false;
    if (a.isAncestor(xa, ja) != b.isAncestor(xb, jb)) return false;
    if (a.isAncestor(ja, xa) != b.isAncestor(jb, xb)) return false;
  }
  return true;
}

}  // namespace

Pairing suggestPairs(const Character& a, const Character& b) {
  Pairing out;
  const Skeleton& sa = a.skeleton;
  const Skeleton& sb = b.skeleton;
  if (sa.joints.empty() || sb.joints.empty()) return out;
  const BodyPlan pa = findBodyPlan(a);
  const BodyPlan pb = findBodyPlan(b);
  out.pairs.emplace_back(pa.root, pb.root);

  std::map<std::string, int> rolesB;
  for (const auto& [key, j] : majorJoints(pb)) rolesB.emplace(key, j);
  for (const auto& [key, ja] : majorJoints(pa)) {
    auto it = rolesB.find(key);
    if (it == rolesB.end()) continue;
    if (keepsAncestry(out, ja, it->second, sa, sb)) out.pairs.emplace_back(ja, it->second);
  }
  std::sort(out.pairs.begin() + 1, out.pairs.end());
  return out;
}

nlohmann::json pairingToJson(const Pairing& pairing, const Skeleton& a, const Skeleton& b) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [ja, jb] : pairing.pairs)
    pairs.push_back(nlohmann::json::array({a.jointName(ja), b.jointName(jb)}));
  return nlohmann::json{{"pairs", pairs}};
}

Pairing pairingFromJson(const nlohmann::json& json, const Skeleton& a, const Skeleton& b) {
  if (!json.is_object() || !json.contains("pairs"))
    throw InputError("pairing: expected an object with \"pairs\"");
  const nlohmann::json& pairs = json["pairs"];
  if (!pairs.is_array()) throw InputError("pairing: \"pairs\" is not an array");
  Pairing out;
  std::vector<int> usedA(a.joints.size(), -1), usedB(b.joints.size(), -1);  // the pair using each joint
  std::vector<std::string> names;                                            // "pair (x, y)" per pair
  for (size_t i = 0; i < pairs.size(); ++i) {
    const nlohmann::json& e = pairs[i];
    const std::string where = "pair " + std::to_string(i) + ": ";
    if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_string())
      throw PairingError(where + "expected an array of two joint names, got " + e.dump(), int(i));
    const std::string na = e[0].get<std::string>(), nb = e[1].get<std::string>();
    const int ja = a.jointByName(na), jb = b.jointByName(nb);
    if (ja < 0) throw PairingError(where + "'" + na + "' is not a joint of A", int(i));
    if (jb < 0) throw PairingError(where + "'" + nb + "' is not a joint of B", int(i));
    names.push_back("pair (" + na + ", " + nb + ")");
    // Worded as validateMajorPairs words it (major_pairs.h), which sees pairings made in code.
    auto once = [&](int used, const std::string& name, const char* side) {
      if (used >= 0)
        throw PairingError(names[i] + ": " + name + " of " + side + " is used twice, also in " + names[used], int(i));
    };
    once(usedA[ja], na, "A");
    once(usedB[jb], nb, "B");
    usedA[ja] = usedB[jb] = int(i);
    out.pairs.emplace_back(ja, jb);
  }
  return out;
}

}  // namespace sm
