#include "align/bone_axis_rotation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "align/input_checks.h"
#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace sm {

void BoneAxisOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("bone axis rotation option out of range: ") + what);
  };
  require(alpha >= 0 && beta >= 0, "α and β must be >= 0");
  require(gamma >= 0, "γ must be >= 0");
  require(form == Eq65Form::Product || form == Eq65Form::OnePlus, "unknown Eq. 6.5 form");
  require(window > 0 && window <= std::numbers::pi, "the search window must be in (0, π]");
  require(scanSteps >= 8, "scan steps must be >= 8");
  require(tolerance > 0, "tolerance must be > 0");
}

BoneAxisCost::BoneAxisCost(const BoneAxisInput& input, const BoneAxisOptions& options)
    : options_(options), frame_(input.axis) {
  static const char* where = "bone axis rotation (Eq. 6.5)";
  options.validate();
  hasLoops_ = !input.loopA.empty() || !input.loopB.empty();
  if (hasLoops_) {
    requireInput(!input.loopA.empty() && !input.loopB.empty(), where,
                 "one parent boundary loop is empty and the other is not");
    loopA_ = makePolarLoop(frame_, input.loopA, input.partnerA, "loop A");
    loopB_ = makePolarLoop(frame_, input.loopB, input.partnerB, "loop B");
  }
  requireInput(input.childA.size() == input.childB.size(), where,
               std::to_string(input.childA.size()) + " children of A but " + std::to_string(input.childB.size()) +
                   " of B");
  requireUnitVectors(input.childA, "childA", where);
  requireUnitVectors(input.childB, "childB", where);
  childA_.assign(input.childA.begin(), input.childA.end());
  requireInput(input.surface.allFinite(), where, "the surfaces' fit is not finite");
  surface_ = input.surface;
  for (const Vec3& v : input.childB) {
    const Vec3 along = v.dot(frame_.axis) * frame_.axis, across = v - along;
    childAlong_.push_back(along);
    childAcross_.push_back(across);
    childTurned_.push_back(frame_.axis.cross(across));
  }
}

double BoneAxisCost::parentTerm(double phi) const {
  if (!hasLoops_) return 0;
  // A's vertices on B turned by φ, then B's turned vertices on A.
  double sumA = 0, sumB = 0;
  for (size_t a = 0; a < loopA_.angle.size(); ++a) {
    const double c = 0.5 * arcLength(loopA_.partner[a], bracketTarget(bracketAngle(loopA_.angle[a], loopB_, phi), loopB_));
    sumA += c * c;
  }
  for (size_t b = 0; b < loopB_.angle.size(); ++b) {
    const double c = 0.5 * arcLength(loopB_.partner[b], bracketTarget(bracketAngle(loopB_.angle[b] + phi, loopA_), loopA_));
    sumB += c * c;
  }
  return sumA / static_cast<double>(loopA_.angle.size()) + sumB / static_cast<double>(loopB_.angle.size());
}

double BoneAxisCost::childTerm(double phi) const {
  if (childA_.empty()) return 0;
  const double cs = std::cos(phi), sn = std::sin(phi);
  double sum = 0;
  for (size_t k = 0; k < childA_.size(); ++k) {
    const double c = arcLength(childA_[k], childAlong_[k] + cs * childAcross_[k] + sn * childTurned_[k]);
    sum += c * c;
  }
  return sum / static_cast<double>(childA_.size());
}

double BoneAxisCost::surfaceTerm(double phi) const {
  if (!hasSurface()) return 0;
  return std::max(0.0, 2 * (surface_.norm() - surface_.x() * std::cos(phi) - surface_.y() * std::sin(phi)));
}

double BoneAxisCost::operator()(double phi) const {
  const bool product = options_.form == Eq65Form::Product;
  double cost = 1;
  if (hasLoops_) cost *= std::pow((product ? 0 : 1) + parentTerm(phi), options_.alpha);
  if (hasChildren()) cost *= std::pow((product ? 0 : 1) + childTerm(phi), options_.beta);
  if (hasSurface()) cost *= std::pow((product ? 0 : 1) + surfaceTerm(phi), options_.gamma);
  return hasLoops_ || hasChildren() || hasSurface() ? cost : 0;
}

BoneAxisRotation boneAxisRotation(const BoneAxisInput& input, const BoneAxisOptions& options) {
  const BoneAxisCost cost(input, options);
  BoneAxisRotation out;
  out.determined = cost.hasLoops() || cost.hasChildren() || cost.hasSurface();
  if (!out.determined) return out;

  // The whole circle: scanSteps angles from 0 (−π and π are one). A window: from −window to
  // window, both ends included.
  const bool circle = options.window >= std::numbers::pi;
  const double step = 2 * options.window / options.scanSteps, start = circle ? 0 : -options.window;
  const int angles = circle ? options.scanSteps : options.scanSteps + 1;
  double best = 0, bestCost = cost(0);
  for (int i = 0; i < angles; ++i) {
    const double phi = start + i * step, c = cost(phi);
    if (c < bestCost) best = phi, bestCost = c;
  }
  // Golden-section search in [best − step, best + step], inside the window; every evaluated angle
  // may be the answer.
  const double g = (std::sqrt(5.0) - 1) / 2;
  double lo = best - step, hi = best + step;
  if (!circle) lo = std::max(lo, -options.window), hi = std::min(hi, options.window);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = cost(x1), f2 = cost(x2);
  auto consider = [&](double x, double f) {
    if (f < bestCost) best = x, bestCost = f;
  };
  consider(x1, f1);
  consider(x2, f2);
  while (hi - lo > options.tolerance) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = cost(x1);
      consider(x1, f1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = cost(x2);
      consider(x2, f2);
    }
  }
  out.angle = wrapAngle(best);
  if (out.angle > std::numbers::pi) out.angle -= 2 * std::numbers::pi;
  out.rotation = Eigen::AngleAxisd(out.angle, cost.frame().axis).toRotationMatrix();
  out.cost = bestCost;
  return out;
}

}  // namespace sm
