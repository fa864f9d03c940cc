#include "pairing/body_plan.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace sm {
namespace {

/// Removes the component of v along the unit vector n.
Vec3 reject(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

/// The signed coordinate axis within 40° of v (unit), or v itself.
Vec3 snapToAxis(const Vec3& v) {
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      Vec3 axis = Vec3::Zero();
      axis[k] = s;
      if (v.dot(axis) > std::cos(40.0 * M_PI / 180.0)) return axis;
    }
  return v;
}

/// Any unit vector orthogonal to unit n.
Vec3 anyOrthogonal(const Vec3& n) {
  Vec3 t = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return reject(t, n).normalized();
}

struct Analysis {
  const Skeleton& s;
  std::vector<JointName> names;
  std::vector<std::vector<int>> kids;  // relevant children
  std::vector<int> depth, size, height;
  std::vector<Vec3> pos, centroid;

  explicit Analysis(const Skeleton& skeleton) : s(skeleton) {}

  double bone(const std::vector<int>& chain, int i) const {
    if (i < 0 || i + 1 >= static_cast<int>(chain.size())) return 0.0;
    return (pos[chain[i + 1]] - pos[chain[i]]).norm();
  }
};

/// Sets girdle/root/mid/end of a limb chain (see findBodyPlan's documentation).
void assignSlots(const Analysis& an, Limb& limb) {
  const std::vector<int>& c = limb.chain;
  const int n = static_cast<int>(c.size());
  auto firstWith = [&](std::initializer_list<Part> parts) {
    for (int i = 0; i < n; ++i)
      for (Part p : parts)
        if (an.names[c[i]].part == p) return i;
    return -1;
  };
  const bool girdleNamed = n >= 2 && an.names[c[0]].part == Part::Clavicle;
  int lo = girdleNamed ? 1 : 0;
  int r = -1, m = -1, e = -1;
  const int iEnd = firstWith({Part::Hand, Part::Foot});
  const int iMid = firstWith({Part::ForeArm, Part::Shin});
  const int iRoot = firstWith({Part::UpperArm, Part::Thigh});
  if (iEnd >= 0) {
    e = iEnd;
    m = e - 1 >= lo ? e - 1 : -1;
    r = e - 2 >= lo ? e - 2 : -1;
  } else if (iMid >= 0) {
    m = iMid;
    r = m - 1 >= lo ? m - 1 : -1;
    e = m + 1 < n ? m + 1 : -1;
  } else if (iRoot >= 0) {
    r = iRoot;
    m = r + 1 < n ? r + 1 : -1;
    e = r + 2 < n ? r + 2 : -1;
  } else {
    // The two consecutive longest bones; a short first bone is a girdle (clavicle, pelvis side).
    if (!girdleNamed && n >= 3 && an.bone(c, 0) < 0.5 * an.bone(c, 1)) lo = 1;
    lo = std::min(lo, n - 1);
    double best = -1.0;
    for (int i = lo; i < n; ++i) {
      const double score = an.bone(c, i) + an.bone(c, i + 1);
      if (score > best + 1e-12) {
        best = score;
        r = i;
      }
    }
    m = r + 1 < n ? r + 1 : -1;
    e = r + 2 < n ? r + 2 : -1;
  }
  if (r < 0 && m > lo) r = m - 1;
  limb.root = r >= 0 ? c[r] : -1;
  limb.mid = m >= 0 ? c[m] : -1;
  limb.end = e >= 0 ? c[e] : -1;
  const int first = r >= 0 ? r : (m >= 0 ? m : e);
  limb.girdle = first > 0 ? c[first - 1] : -1;
}

}  // namespace

BodyPlan findBodyPlan(const Character& character) {
  const Skeleton& s = character.skeleton;
  const int J = static_cast<int>(s.joints.size());
  BodyPlan plan;
  plan.relevant.assign(J, false);
  if (J == 0) return plan;
  plan.root = s.mainRoot();
  Analysis an(s);

  an.names.resize(J);
  an.pos.resize(J);
  an.depth.assign(J, 0);
  for (int j = 0; j < J; ++j) {
    an.names[j] = parseJointName(s.jointName(j));
    an.pos[j] = s.dressPosition(j);
    for (int p = s.joints[j].parent; p >= 0; p = s.joints[p].parent) ++an.depth[j];
  }
  // Joints ordered deepest first, so that children come before parents.
  std::vector<int> byDepth(J);
  std::iota(byDepth.begin(), byDepth.end(), 0);
  std::stable_sort(byDepth.begin(), byDepth.end(),
                   [&](int x, int y) { return an.depth[x] > an.depth[y]; });

  std::vector<bool> deforming(J, character.skin.joints.empty());
  for (size_t i = 0; i < character.skin.joints.size(); ++i) {
    const int j = character.skin.joints[i];
    if (j >= 0 && j < J && character.skin.weights[i] > 0.0f) deforming[j] = true;
  }
  for (const Accessory& acc : character.accessories)
    if (acc.joint >= 0 && acc.joint < J) deforming[acc.joint] = true;
  const std::vector<std::vector<int>> allKids = s.children();
  for (int j : byDepth) {
    const bool inMain = j == plan.root || s.isAncestor(plan.root, j);
    if (!inMain) continue;
    bool r = j == plan.root || (deforming[j] && !an.names[j].helper);
    for (int c : allKids[j]) r = r || plan.relevant[c];
    plan.relevant[j] = r;
  }
  an.kids.resize(J);
  for (int j = 0; j < J; ++j)
    for (int c : allKids[j])
      if (plan.relevant[c]) an.kids[j].push_back(c);

  // Subtree size, height and centroid of relevant joints.
  an.size.assign(J, 0);
  an.height.assign(J, 0);
  an.centroid.assign(J, Vec3::Zero());
  std::vector<Vec3> sum(J, Vec3::Zero());
  for (int j : byDepth) {
    if (!plan.relevant[j]) continue;
    an.size[j] = 1;
    sum[j] = an.pos[j];
    for (int c : an.kids[j]) {
      an.size[j] += an.size[c];
      an.height[j] = std::max(an.height[j], an.height[c] + 1);
      sum[j] += sum[c];
    }
    an.centroid[j] = sum[j] / an.size[j];
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300), origin = Vec3::Zero();
  int count = 0;
  for (int j = 0; j < J; ++j)
    if (plan.relevant[j]) {
      lo = lo.cwiseMin(an.pos[j]);
      hi = hi.cwiseMax(an.pos[j]);
      origin += an.pos[j];
      ++count;
    }
  origin /= count;
  double diag = (hi - lo).norm();
  if (!(diag > 0)) diag = 1.0;
  const double tau = 0.02 * diag;

  // Lateral axis: principal direction of mirror-sibling differences.
  Mat3 M = Mat3::Zero();
  for (int j = 0; j < J; ++j) {
    const std::vector<int>& k = an.kids[j];
    for (size_t x = 0; x < k.size(); ++x)
      for (size_t y = x + 1; y < k.size(); ++y)
        if (an.size[k[x]] == an.size[k[y]] && an.height[k[x]] == an.height[k[y]]) {
          const Vec3 d = an.centroid[k[x]] - an.centroid[k[y]];
          M += d * d.transpose();
        }
  }
  Vec3 lateral = Vec3::UnitX();
  if (M.trace() > 1e-12 * diag * diag) {
    Eigen::SelfAdjointEigenSolver<Mat3> eig(M);
    lateral = eig.eigenvectors().col(2).normalized();
  }
  auto latOf = [&](const Vec3& p) { return (p - origin).dot(lateral); };

  // Center line and limb starts.
  std::vector<bool> center(J, false);
  std::map<int, std::vector<int>> starts;  // attachment -> lateral children
  std::vector<int> queue{plan.root};
  center[plan.root] = true;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int j = queue[q];
    for (int c : an.kids[j]) {
      if (std::abs(latOf(an.centroid[c])) <= tau) {
        center[c] = true;
        queue.push_back(c);
      } else {
        starts[j].push_back(c);
      }
    }
  }
  // Spine: largest center children from the root.
  plan.spine.push_back(plan.root);
  for (;;) {
    int best = -1;
    for (int c : an.kids[plan.spine.back()])
      if (center[c] && (best < 0 || an.size[c] > an.size[best])) best = c;
    if (best < 0) break;
    plan.spine.push_back(best);
  }
  for (int j : plan.spine)
    if (an.names[j].part == Part::Head && plan.head < 0) plan.head = j;
  if (plan.head < 0 && plan.spine.size() > 1) plan.head = plan.spine.back();

  // Limb chains, slots.
  struct Start {
    int attach;
    Limb limb;
  };
  std::vector<Start> raw;
  for (const auto& [attach, list] : starts)
    for (int c : list) {
      Start st{attach, {}};
      int cur = c;
      st.limb.chain.push_back(cur);
      while (an.kids[cur].size() == 1) {
        cur = an.kids[cur][0];
        st.limb.chain.push_back(cur);
      }
      assignSlots(an, st.limb);
      raw.push_back(std::move(st));
    }
  std::stable_sort(raw.begin(), raw.end(), [&](const Start& x, const Start& y) {
    return an.depth[x.attach] < an.depth[y.attach] ||
           (an.depth[x.attach] == an.depth[y.attach] && x.attach < y.attach);
  });

  // Up: the limbs of the first attachment that has chains of two joints or more point down
  // (start minus end); if they disagree (a spider's arched legs), the head is up from the root.
  Vec3 up = Vec3::Zero();
  int firstAttach = raw.empty() ? plan.root : raw[0].attach;
  for (const Start& st : raw)
    if (st.limb.chain.size() >= 2) {
      Vec3 sumDir = Vec3::Zero();
      int n = 0;
      for (const Start& o : raw)
        if (o.attach == st.attach && o.limb.chain.size() >= 2) {
          const Vec3 d = reject(an.pos[o.limb.chain.front()] - an.pos[o.limb.chain.back()], lateral);
          if (d.norm() > 1e-9 * diag) sumDir += d.normalized();
          ++n;
        }
      if (sumDir.norm() > 0.5 * n) {
        up = sumDir;
        firstAttach = st.attach;
      }
      break;
    }
  if (up.norm() == 0 && plan.head >= 0) up = reject(an.pos[plan.head] - an.pos[plan.root], lateral);
  up = up.norm() > 1e-12 ? snapToAxis(up.normalized()) : Vec3::UnitY();
  lateral = reject(lateral, up);
  lateral = lateral.norm() > 1e-9 ? lateral.normalized() : anyOrthogonal(up);

  // Forward: the head seen from the first attachment, else the toes or knees of its limbs.
  Vec3 forward = Vec3::Zero();
  if (plan.head >= 0) {
    const Vec3 v = an.pos[plan.head] - an.pos[firstAttach];
    const Vec3 h = reject(reject(v, up), lateral);
    if (h.norm() > 0.5 * std::abs(v.dot(up)) && h.norm() > 0.05 * diag) forward = h;
  }
  if (forward.norm() == 0) {
    for (const Start& st : raw) {
      if (st.attach != firstAttach) continue;
      const Limb& l = st.limb;
      auto it = std::find(l.chain.begin(), l.chain.end(), l.end);
      if (l.end >= 0 && it + 1 != l.chain.end()) forward += an.pos[*(it + 1)] - an.pos[l.end];
      else if (l.root >= 0 && l.mid >= 0 && l.end >= 0)
        forward += an.pos[l.mid] - 0.5 * (an.pos[l.root] + an.pos[l.end]);
    }
    forward = reject(reject(forward, up), lateral);
  }
  if (forward.norm() < 1e-9 * diag) forward = up.cross(lateral);
  forward.normalize();
  Vec3 left = up.cross(forward).normalized();
  if (lateral.dot(left) < 0) lateral = -lateral;

  // Sides: names where they say, geometry elsewhere; if the names disagree with geometry on
  // most limbs, the geometric frame is mirrored.
  int agree = 0, disagree = 0;
  std::vector<Side> nameSide(raw.size(), Side::None), geoSide(raw.size(), Side::None);
  for (size_t i = 0; i < raw.size(); ++i) {
    int l = 0, r = 0;
    for (int j : raw[i].limb.chain) {
      l += an.names[j].side == Side::Left;
      r += an.names[j].side == Side::Right;
    }
    nameSide[i] = l > r ? Side::Left : (r > l ? Side::Right : Side::None);
    const double x = latOf(an.centroid[raw[i].limb.chain[0]]);
    geoSide[i] = x > 0 ? Side::Left : Side::Right;
    if (nameSide[i] != Side::None) (nameSide[i] == geoSide[i] ? agree : disagree)++;
  }
  if (disagree > agree) {
    lateral = -lateral;
    forward = -forward;
    left = -left;
    for (Side& g : geoSide) g = g == Side::Left ? Side::Right : Side::Left;
  }
  for (size_t i = 0; i < raw.size(); ++i)
    raw[i].limb.side = nameSide[i] != Side::None ? nameSide[i] : geoSide[i];
  plan.up = up;
  plan.forward = forward;
  plan.left = left;

  // Head appendages versus body limbs.
  auto isHeadGroup = [&](const Start& st) {
    bool limbName = false, headName = false;
    for (int j : st.limb.chain) {
      const Part p = an.names[j].part;
      limbName = limbName || isStrongLimbPart(p) || p == Part::Arm || p == Part::Leg ||
                 p == Part::UpperLeg || p == Part::LowerLeg || p == Part::Toe || p == Part::Finger;
      headName = headName || p == Part::Ear || p == Part::Eye || p == Part::Jaw || p == Part::Horn;
    }
    if (limbName) return false;
    if (headName) return true;
    if (plan.head >= 0 && (st.attach == plan.head || s.isAncestor(plan.head, st.attach))) return true;
    if (st.attach == firstAttach) return false;
    const Vec3 v = an.pos[st.limb.chain.back()] - an.pos[st.attach];
    return v.dot(up) > 0.5 * v.norm();
  };

  // Body groups: per attachment, the k-th left and k-th right chain (hind to front).
  struct Group {
    int attach;
    double fwd;
    std::vector<Limb> members;
  };
  // A single-joint chain beside longer limbs is loose (an IK foot parented to the root).
  bool longChains = false;
  for (const Start& st : raw) longChains = longChains || (st.limb.chain.size() >= 2 && !isHeadGroup(st));
  auto classOf = [&](const Start& st) {
    if (isHeadGroup(st)) return 1;
    return longChains && st.limb.chain.size() == 1 ? 2 : 0;
  };
  std::vector<Group> body, head, loose;
  for (size_t i = 0; i < raw.size();) {
    size_t e = i;
    while (e < raw.size() && raw[e].attach == raw[i].attach) ++e;
    const int attach = raw[i].attach;
    for (int cls : {0, 1, 2}) {
      std::vector<Limb> lefts, rights;
      for (size_t k = i; k < e; ++k)
        if (classOf(raw[k]) == cls)
          (raw[k].limb.side == Side::Left ? lefts : rights).push_back(raw[k].limb);
      auto byFwd = [&](const Limb& x, const Limb& y) {
        return an.pos[x.chain[0]].dot(forward) < an.pos[y.chain[0]].dot(forward) - 1e-12 * diag;
      };
      std::stable_sort(lefts.begin(), lefts.end(), byFwd);
      std::stable_sort(rights.begin(), rights.end(), byFwd);
      for (size_t k = 0; k < std::max(lefts.size(), rights.size()); ++k) {
        Group g{attach, 0.0, {}};
        if (k < lefts.size()) g.members.push_back(lefts[k]);
        if (k < rights.size()) g.members.push_back(rights[k]);
        for (const Limb& l : g.members) g.fwd += an.pos[l.chain[0]].dot(forward) / g.members.size();
        (cls == 0 ? body : cls == 1 ? head : loose).push_back(std::move(g));
      }
    }
    i = e;
  }
  for (size_t g = 0; g < body.size(); ++g) {
    const LimbKind kind = g == 0 ? LimbKind::Hind
                          : g + 1 == body.size() ? LimbKind::Front
                                                 : LimbKind::Middle;
    for (Limb& l : body[g].members) {
      l.kind = kind;
      l.kindIndex = kind == LimbKind::Middle ? static_cast<int>(g) - 1 : 0;
      plan.limbs.push_back(l);
    }
  }
  for (size_t g = 0; g < head.size(); ++g)
    for (Limb& l : head[g].members) {
      l.kind = LimbKind::Head;
      l.kindIndex = static_cast<int>(g);
      plan.limbs.push_back(l);
    }
  for (size_t g = 0; g < loose.size(); ++g)
    for (Limb& l : loose[g].members) {
      l.kind = LimbKind::Loose;
      l.kindIndex = static_cast<int>(g);
      plan.limbs.push_back(l);
    }

  // Pelvis, chest, neck, tail.
  if (!body.empty()) plan.pelvis = body.front().attach;
  if (body.size() >= 2 && body.back().attach != plan.pelvis) plan.chest = body.back().attach;
  auto spineIndex = [&](int j) {
    auto it = std::find(plan.spine.begin(), plan.spine.end(), j);
    return it == plan.spine.end() ? -1 : static_cast<int>(it - plan.spine.begin());
  };
  const int iHead = plan.head >= 0 ? spineIndex(plan.head) : -1;
  const int iChest = plan.chest >= 0 ? spineIndex(plan.chest) : -1;
  if (iHead >= 0) {
    for (int i = std::max(iChest + 1, 1); i < iHead; ++i)
      if (an.names[plan.spine[i]].part == Part::Neck) {
        plan.neck = plan.spine[i];
        break;
      }
    if (plan.neck < 0 && iChest >= 0 && iChest + 1 < iHead) plan.neck = plan.spine[iChest + 1];
  }
  const int iPelvis = plan.pelvis >= 0 ? spineIndex(plan.pelvis) : 0;
  int bestTail = -1;
  bool bestNamed = false;
  for (int i = 0; i < static_cast<int>(plan.spine.size()); ++i) {
    if (iPelvis >= 0 && i > iPelvis) break;
    for (int c : an.kids[plan.spine[i]]) {
      if (!center[c] || spineIndex(c) >= 0) continue;
      const bool named = an.names[c].part == Part::Tail;
      const bool backward = (an.centroid[c] - an.pos[plan.spine[i]]).dot(forward) <= 0;
      if (!named && !backward) continue;
      if (bestTail < 0 || (named && !bestNamed) ||
          (named == bestNamed && an.size[c] > an.size[bestTail])) {
        bestTail = c;
        bestNamed = named;
      }
    }
  }
  plan.tail = bestTail;
  return plan;
}

std::string describeBodyPlan(const BodyPlan& plan, const Skeleton& s) {
  auto nm = [&](int j) { return j >= 0 ? s.jointName(j) : std::string("-"); };
  std::ostringstream o;
  o << "root " << nm(plan.root) << ", pelvis " << nm(plan.pelvis) << ", chest " << nm(plan.chest)
    << ", neck " << nm(plan.neck) << ", head " << nm(plan.head) << ", tail " << nm(plan.tail)
    << "; up (" << plan.up.transpose() << ") forward (" << plan.forward.transpose() << ")\n";
  static const char* kinds[] = {"hind", "middle", "front", "head", "loose"};
  for (const Limb& l : plan.limbs)
    o << "  " << kinds[static_cast<int>(l.kind)] << l.kindIndex << "."
      << (l.side == Side::Left ? "L" : l.side == Side::Right ? "R" : "C") << ": girdle "
      << nm(l.girdle) << ", root " << nm(l.root) << ", mid " << nm(l.mid) << ", end " << nm(l.end)
      << "\n";
  return o.str();
}

}  // namespace sm
