#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/ik.hpp>

// Closed-form PSM inverse kinematics. Notation: theta_i is joint i's total DH angle
// (theta_i = q_i + constant, DhJoint::constantPart), x_i, y_i, z_i the axes of DH frame i and p_i
// its origin, all in the base frame, whose origin is the RCM (joints 1-3 have a = 0, d1 = d2 = 0).
//
// 1. Wrist yaw frame: T_base_6 = T_target * T_6_tip^-1; p6 is on the yaw axis z6.
// 2. Frame 6 = frame 5 * RotX(-pi/2) TransX(a6) RotZ(theta6), so z6 = y5 and p6 = p5 + a6 x5
//    (x5 is perpendicular to z6). Frame 5 = frame 4 * RotX(-pi/2) RotZ(theta5), so z5 = y4 is
//    perpendicular to the shaft z4 = z3, and the shaft z4 lies in span{x5, y5} = span{x5, z6}.
//    The pitch point p5 = p4 = L z3 is on the shaft line through the RCM (L = d3_total + d4), so
//    p6 = L z3 + a6 x5 and, removing its z6 part, p6 - (p6.z6) z6 = (L z3.x5 + a6) x5: x5 is
//    +-normalize(p6 - (p6.z6) z6). Both signs are tried (within the usual pitch limits
//    z3.x5 = cos q5 > 0 and the + sign is the one). The closed form is undefined when that vector
//    vanishes (the yaw axis passes through the RCM): damped least squares takes over.
// 3. p5 = p6 - a6 x5, L = |p5|, z3 = p5 / L, and q3 follows from L = (D3 + offset3 + q3) + D4.
// 4. Shoulder: R_03 = RotX(pi/2) RotZ(theta1) RotX(-pi/2) RotZ(theta2) RotX(pi/2) (RotZ(theta3)),
//    whose z column is z3 = (cos th1 sin th2, -cos th2, sin th1 sin th2); with the dVRK offsets
//    (theta1 = q1 + pi/2, theta2 = q2 - pi/2) that is (sin q1 cos q2, -sin q2, -cos q1 cos q2).
//    So theta2 = +-acos(-z3y) and theta1 = atan2(z3z / sin th2, z3x / sin th2): two branches
//    (the limits |q2| < pi/2 keep one).
// 5. Roll: y4 = R_03 RotZ(theta4) e_y = -sin th4 x3 + cos th4 y3 must equal z5 = x5 x z6, so
//    theta4 = atan2(-x3.z5, y3.z5), and x4 = cos th4 x3 + sin th4 y3.
// 6. Pitch: x5 = R_04 RotX(-pi/2) RotZ(theta5) e_x = cos th5 x4 - sin th5 z4, so
//    theta5 = atan2(-z4.x5, x4.x5).
// 7. Yaw: likewise x6 = cos th6 x5 - sin th6 z5, so theta6 = atan2(-z5.x6, x5.x6).
// Every step is exact, so each (x5 sign, shoulder branch) pair is a solution; revolute joints may
// also take q + 2 pi k. The candidate within the limits closest to the seed wins and one or two
// Newton steps with J_tip_q remove the rounding left by acos/atan2 (round trip ~1e-12 or better).

namespace sarpd::kinematics {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A solution this far outside a limit counts as inside (rounding), and is clamped onto it.
constexpr double kLimitSlack = 1e-9;
// Below this (m) the yaw axis passes through the RCM, or the pitch point sits on it.
constexpr double kDegenerate = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double violation(double q, double lo, double hi) {
  if (q < lo) return lo - q;
  if (q > hi) return q - hi;
  return 0.0;
}

// Rounding-level violations count as none, so that "inside" compares by distance to the seed.
double effectiveViolation(double v) {
  return v <= kLimitSlack ? 0.0 : v;
}

// The turn q + 2 pi k inside [lo, hi] closest to the seed; if none is inside, the least outside.
double bestTurn(double q, double seed, double lo, double hi) {
  const double k0 = std::round((seed - q) / kTwoPi);
  double best = q + k0 * kTwoPi;
  double best_violation = effectiveViolation(violation(best, lo, hi));
  double best_distance = std::abs(best - seed);
  for (int dk = -3; dk <= 3; ++dk) {
    const double candidate = q + (k0 + dk) * kTwoPi;
    const double v = effectiveViolation(violation(candidate, lo, hi));
    const double d = std::abs(candidate - seed);
    if (v < best_violation || (v == best_violation && d < best_distance)) {
      best = candidate;
      best_violation = v;
      best_distance = d;
    }
  }
  return best;
}

struct Bounds {
  PsmJoints lo;
  PsmJoints hi;
};

PsmJoints clampTo(const PsmJoints& q, const Bounds& b) {
  PsmJoints out;
  for (std::size_t i = 0; i < 6; ++i)
    out[i] = std::clamp(q[i], b.lo[i], b.hi[i]);
  return out;
}

struct Scored {
  PsmJoints q{};
  double violation = std::numeric_limits<double>::infinity();
  double distance = std::numeric_limits<double>::infinity();
};

// Takes each revolute joint's best turn, then scores the candidate against the bounds and seed.
Scored score(PsmJoints q, const Psm& psm, const PsmJoints& seed, const Bounds& b) {
  Scored s;
  s.violation = 0.0;
  s.distance = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    if (psm.chain().joints[i].type == JointType::kRevolute) {
      q[i] = bestTurn(q[i], seed[i], b.lo[i], b.hi[i]);
    }
    s.violation += effectiveViolation(violation(q[i], b.lo[i], b.hi[i]));
    s.distance += (q[i] - seed[i]) * (q[i] - seed[i]);
  }
  s.q = q;
  return s;
}

bool better(const Scored& a, const Scored& b) {
  if (a.violation != b.violation) return a.violation < b.violation;
  return a.distance < b.distance;
}

// Steps 1-7 of the file comment. Returns the number of candidates written (0: degenerate).
int closedFormCandidates(const Psm& psm, const Pose& T_base_tip, const PsmJoints& seed,
                         std::array<PsmJoints, 4>& out) {
  const auto& joints = psm.chain().joints;
  const Pose T_base_6 = T_base_tip * psm.chain().T_last_tip.inverse();
  const Mat3 R6 = T_base_6.linear();
  const Vec3 p6 = T_base_6.translation();
  const Vec3 x6 = R6.col(0);
  const Vec3 z6 = R6.col(2);
  const double a6 = joints[5].a;

  const Vec3 perp = p6 - p6.dot(z6) * z6;
  const double perp_norm = perp.norm();
  if (!(perp_norm > kDegenerate)) return 0;

  int n = 0;
  for (const double sign : {1.0, -1.0}) {
    const Vec3 x5 = (sign / perp_norm) * perp;
    const Vec3 z5 = x5.cross(z6);
    const Vec3 p5 = p6 - a6 * x5;
    const double L = p5.norm();
    if (!(L > kDegenerate)) continue;
    const Vec3 z3 = p5 / L;
    const double q3 = psm.insertionForShaftEnd(L);

    const double acos_th2 = std::acos(std::clamp(-z3.y(), -1.0, 1.0));
    for (const double branch : {1.0, -1.0}) {
      const double th2 = branch * acos_th2;
      const double s2 = std::sin(th2);
      const double th1 = std::abs(s2) > 1e-12
                             ? std::atan2(z3.z() / s2, z3.x() / s2)
                             : seed[0] + joints[0].constantPart();  // shaft on joint 1's axis
      PsmJoints q{};
      q[0] = th1 - joints[0].constantPart();
      q[1] = th2 - joints[1].constantPart();
      q[2] = q3;
      const Mat3 R_03 =
          (dhTransform(joints[0], q[0]) * dhTransform(joints[1], q[1]) * dhTransform(joints[2], q3))
              .linear();
      const Vec3 x3 = R_03.col(0);
      const Vec3 y3 = R_03.col(1);
      const double th4 = std::atan2(-x3.dot(z5), y3.dot(z5));
      const Vec3 x4 = std::cos(th4) * x3 + std::sin(th4) * y3;
      const double th5 = std::atan2(-z3.dot(x5), x4.dot(x5));
      const double th6 = std::atan2(-z5.dot(x6), x5.dot(x6));
      q[3] = th4 - joints[3].constantPart();
      q[4] = th5 - joints[4].constantPart();
      q[5] = th6 - joints[5].constantPart();
      out[static_cast<std::size_t>(n++)] = q;
    }
  }
  return n;
}

void setErrors(IkResult& r, const Psm& psm, const Pose& T_target) {
  const geometry::PoseDistance d = geometry::poseDistance(psm.tipPose(r.q), T_target);
  r.position_error_m = d.translation;
  r.rotation_error_rad = d.rotation;
}

// Newton steps q += J^-1 e with e = T(q)^-1 T_target in the local tangent, each kept only if it
// reduces the error.
PsmJoints polish(const Psm& psm, const Pose& T_target, PsmJoints q, const Bounds& b,
                 int iterations) {
  Mat6 J;
  Vec6 e = geometry::se3Minus(T_target, psm.tipPose(q, &J));
  for (int it = 0; it < iterations && e.norm() > 0.0; ++it) {
    const Vec6 dq = J.partialPivLu().solve(e);
    PsmJoints q_new;
    for (std::size_t i = 0; i < 6; ++i)
      q_new[i] = q[i] + dq[static_cast<Eigen::Index>(i)];
    q_new = clampTo(q_new, b);
    Mat6 J_new;
    const Vec6 e_new = geometry::se3Minus(T_target, psm.tipPose(q_new, &J_new));
    if (!(e_new.norm() < e.norm())) break;
    q = q_new;
    e = e_new;
    J = J_new;
  }
  return q;
}

// dVRK's iterative IK: damped least squares from the seed, projected onto the limits.
IkResult dampedLeastSquares(const Psm& psm, const Pose& T_target, const PsmJoints& seed,
                            const Bounds& b, const IkOptions& options) {
  constexpr double kMaxStep = 0.2;  // rad or m per iteration, so far seeds do not overshoot
  PsmJoints q = clampTo(seed, b);
  const Mat6 damping = options.dls_lambda * options.dls_lambda * Mat6::Identity();
  for (int it = 0; it < options.dls_max_iterations; ++it) {
    Mat6 J;
    const Vec6 e = geometry::se3Minus(T_target, psm.tipPose(q, &J));
    if (e.head<3>().norm() < 1e-3 * options.accept_position_m &&
        e.tail<3>().norm() < 1e-3 * options.accept_rotation_rad) {
      break;
    }
    Vec6 dq = (J.transpose() * J + damping).ldlt().solve(J.transpose() * e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(largest)) break;
    if (largest > kMaxStep) dq *= kMaxStep / largest;
    for (std::size_t i = 0; i < 6; ++i)
      q[i] += dq[static_cast<Eigen::Index>(i)];
    q = clampTo(q, b);
  }
  IkResult r;
  r.q = score(q, psm, seed, b).q;  // the roll turn closest to the seed
  r.q = clampTo(r.q, b);
  setErrors(r, psm, T_target);
  if (r.position_error_m <= options.accept_position_m &&
      r.rotation_error_rad <= options.accept_rotation_rad) {
    r.status = IkStatus::kOk;
    return r;
  }
  // No geometric solution: report the seed and how far its pose is from the target.
  IkResult out{seed, IkStatus::kUnreachable, 0.0, 0.0};
  setErrors(out, psm, T_target);
  return out;
}

}  // namespace

void IkOptions::validate() const {
  const auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!nonNegative(min_shaft_end_distance)) {
    throw Error::inOptions(
        "IkOptions", "min_shaft_end_distance",
        fmt::format("must be a finite distance >= 0 m, got {}", min_shaft_end_distance));
  }
  if (polish_iterations < 0 || polish_iterations > 100) {
    throw Error::inOptions("IkOptions", "polish_iterations",
                           fmt::format("must be in [0, 100], got {}", polish_iterations));
  }
  if (!nonNegative(dls_lambda)) {
    throw Error::inOptions("IkOptions", "dls_lambda",
                           fmt::format("must be finite and >= 0, got {}", dls_lambda));
  }
  if (dls_max_iterations < 0 || dls_max_iterations > 100000) {
    throw Error::inOptions("IkOptions", "dls_max_iterations",
                           fmt::format("must be in [0, 100000], got {}", dls_max_iterations));
  }
  if (!positive(accept_position_m)) {
    throw Error::inOptions("IkOptions", "accept_position_m",
                           fmt::format("must be finite and > 0, got {}", accept_position_m));
  }
  if (!positive(accept_rotation_rad)) {
    throw Error::inOptions("IkOptions", "accept_rotation_rad",
                           fmt::format("must be finite and > 0, got {}", accept_rotation_rad));
  }
}

std::string_view ikStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kClamped:
      return "clamped";
    case IkStatus::kUnreachable:
      return "unreachable";
  }
  return "unreachable";
}

IkResult ik(const Psm& psm, const Pose& T_base_tip_target, std::span<const double> seed_in,
            const IkOptions& options) {
  options.validate();
  if (!seed_in.empty() && seed_in.size() != 6) {
    throw Error(
        fmt::format("ik: the seed must have 6 joint values (or none), got {}", seed_in.size()));
  }
  PsmJoints seed{};
  for (std::size_t i = 0; i < seed_in.size(); ++i) {
    seed[i] = std::isfinite(seed_in[i]) ? seed_in[i] : 0.0;
  }
  if (!T_base_tip_target.matrix().allFinite()) {
    return IkResult{seed, IkStatus::kUnreachable, kNaN, kNaN};
  }

  Bounds b{psm.lowerLimits(), psm.upperLimits()};
  b.lo[2] = std::max(b.lo[2], psm.insertionForShaftEnd(options.min_shaft_end_distance));
  if (b.lo[2] > b.hi[2]) b.lo[2] = b.hi[2];  // the shaft cannot reach that far: stay at the end

  std::array<PsmJoints, 4> candidates;
  const int n = closedFormCandidates(psm, T_base_tip_target, seed, candidates);
  if (n == 0) return dampedLeastSquares(psm, T_base_tip_target, seed, b, options);

  Scored best;
  for (int i = 0; i < n; ++i) {
    const Scored s = score(candidates[static_cast<std::size_t>(i)], psm, seed, b);
    if (better(s, best)) best = s;
  }
  IkResult r;
  r.q = clampTo(best.q, b);
  if (best.violation == 0.0) {
    r.q = polish(psm, T_base_tip_target, r.q, b, options.polish_iterations);
    r.status = IkStatus::kOk;
  } else {
    r.status = IkStatus::kClamped;
  }
  setErrors(r, psm, T_base_tip_target);
  return r;
}

}  // namespace sarpd::kinematics
