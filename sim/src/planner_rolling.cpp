// One rolling step: Levenberg-Marquardt over the finger counts and the object's free pose
// components. The residuals are per finger the normal one (FCL signed distance + squeeze) and the
// tangential slide of its contact point (a material point of the link vs one of the object), so
// where rolling is feasible the solution rolls every contact, and elsewhere it slides least.
#include "planner_rolling.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace fingerbench::sim::detail {
namespace {

namespace kin = core::kinematics;

constexpr int kFingers = core::kFingerCount;
constexpr int kRowsPerFinger = 5;  // normal, slide x/y/z (palm axes; the normal part is 0),
                                   // the second link's normal of a wrapping finger
constexpr int kRows = kFingers * kRowsPerFinger;
// Unknowns are scaled so that one unit moves a contact by roughly the same fraction of a
// millimetre: 100 counts ~ 0.2 mm at the fingertip, translations in mm, rotations in units of
// 0.02 rad (~1 mm at the catalogue objects' radii). Residuals are in mm.
constexpr double kCountScale = 100.0;
constexpr double kTranslationScale = 1e-3;
constexpr double kRotationScale = 0.02;
constexpr double kResidualScale = 1e3;
// The normal residual weighs more: the distance must hold while the slide is minimised, and
// FCL's distances are only good to ~1 um, so it cannot be pushed further.
constexpr double kNormalWeight = 10.0;
// Forward differences of 0.05 units (5 counts, 50 um, 1 mrad): far above FCL's distance noise,
// small enough for the curvature of the catalogue's surfaces (second-order error < 0.1 um).
constexpr double kDifferenceStep = 0.05;
constexpr int kMaxIterations = 30;
constexpr double kConvergedCost = 1e-8;  // mm^2: every residual below ~0.1 um

// Two unit vectors across `direction`, or the three palm axes when there is no direction.
Eigen::Matrix<double, 3, Eigen::Dynamic> complement(const Eigen::Vector3d& direction) {
  if (!(direction.norm() > 0.0)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d u = direction.normalized();
  const Eigen::Vector3d a = u.unitOrthogonal();
  Eigen::Matrix<double, 3, Eigen::Dynamic> basis(3, 2);
  basis.col(0) = a;
  basis.col(1) = u.cross(a);
  return basis;
}

class StepProblem {
 public:
  StepProblem(const ContactScene& scene, const Eigen::Isometry3d& object_a,
              const core::MotorCounts& touch_a,
              const std::array<FingerContact, kFingers>& contacts_a, std::int32_t spread_counts,
              const StepMotion& motion, double target_m, const std::array<bool, kFingers>& wraps)
      : scene_(scene),
        object_a_(object_a),
        q_a_(kin::joint_angles(touch_a)),
        contacts_a_(contacts_a),
        spread_counts_(spread_counts),
        motion_(motion),
        target_m_(target_m),
        wraps_(wraps) {}

  int unknowns() const { return kFingers + motion_.free_count(); }

  Eigen::VectorXd to_x(const RollingGuess& g) const {
    Eigen::VectorXd x(unknowns());
    for (int k = 0; k < kFingers; ++k) x(k) = g.counts[static_cast<std::size_t>(k)] / kCountScale;
    const auto nt = motion_.free_translation.cols();
    for (Eigen::Index j = 0; j < motion_.free_count(); ++j) {
      x(kFingers + j) = g.free(j) / (j < nt ? kTranslationScale : kRotationScale);
    }
    return x;
  }
  RollingGuess from_x(const Eigen::VectorXd& x) const {
    RollingGuess g;
    for (int k = 0; k < kFingers; ++k) g.counts[static_cast<std::size_t>(k)] = x(k) * kCountScale;
    g.free.resize(motion_.free_count());
    const auto nt = motion_.free_translation.cols();
    for (Eigen::Index j = 0; j < motion_.free_count(); ++j) {
      g.free(j) = x(kFingers + j) * (j < nt ? kTranslationScale : kRotationScale);
    }
    return g;
  }
  Eigen::Isometry3d pose(const RollingGuess& g) const {
    const auto nt = motion_.free_translation.cols();
    const auto nr = motion_.free_rotation.cols();
    const Eigen::Vector3d t = motion_.translation + motion_.free_translation * g.free.head(nt);
    const Eigen::Vector3d r = motion_.rotation + motion_.free_rotation * g.free.tail(nr);
    return moved(object_a_, t, r);
  }

  // Residuals of every finger (only_finger < 0) or of one finger, into r.
  void residuals(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r,
                 int only_finger = -1) const {
    const RollingGuess g = from_x(x);
    const Eigen::Isometry3d object_b = pose(g);
    const kin::JointAngles q_b = angles(g.counts, spread_counts_);
    for (int f = 1; f <= kFingers; ++f) {
      if (only_finger > 0 && f != only_finger) continue;
      const auto k = static_cast<std::size_t>(f - 1);
      const Eigen::Index row = (f - 1) * kRowsPerFinger;
      if (wraps_[k]) {
        const double proximal = scene_.link_distance(f, kin::Link::Proximal, q_b, object_b);
        const double distal = scene_.link_distance(f, kin::Link::Distal, q_b, object_b);
        r(row) = kNormalWeight * kResidualScale * (proximal - target_m_);
        r(row + 4) = kNormalWeight * kResidualScale * (distal - target_m_);
      } else {
        r(row) =
            kNormalWeight * kResidualScale * (scene_.finger_distance(f, q_b, object_b) - target_m_);
        r(row + 4) = 0.0;
      }
      Eigen::Vector3d slide =
          contact_slide(scene_.hand(), f, contacts_a_[k], q_a_, object_a_, q_b, object_b);
      if (wraps_[k]) {
        // A wrapping finger's two contacts cannot both roll: the object slides along the
        // finger's curl (the link's x) into the crook; across the finger it still rolls.
        const Eigen::Vector3d along =
            kin::link_pose(scene_.hand(), f, contacts_a_[k].link, q_a_).linear().col(0);
        slide -= slide.dot(along) * along;
      }
      r.segment<3>(row + 1) = kResidualScale * slide;
    }
  }

  // Forward differences; a finger's count moves only that finger's rows.
  void jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& r, Eigen::MatrixXd& jac) const {
    Eigen::VectorXd shifted(kRows);
    for (int j = 0; j < unknowns(); ++j) {
      Eigen::VectorXd xj = x;
      xj(j) += kDifferenceStep;
      shifted = r;
      residuals(xj, shifted, j < kFingers ? j + 1 : -1);
      jac.col(j) = (shifted - r) / kDifferenceStep;
    }
  }

 private:
  const ContactScene& scene_;
  const Eigen::Isometry3d& object_a_;
  kin::JointAngles q_a_;
  const std::array<FingerContact, kFingers>& contacts_a_;
  std::int32_t spread_counts_;
  const StepMotion& motion_;
  double target_m_;
  std::array<bool, kFingers> wraps_;
};

}  // namespace

kin::JointAngles angles(const std::array<double, kFingers>& counts, std::int32_t spread_counts) {
  core::MotorCounts base{};
  base[static_cast<std::size_t>(core::Motor::Spread)] = spread_counts;
  kin::JointAngles q = kin::joint_angles(base);
  for (std::size_t k = 0; k < kFingers; ++k) {
    q.proximal_rad[k] = counts[k] * kin::proximal_rad(1);
    q.distal_rad[k] = counts[k] * kin::distal_coupled_rad(1);
  }
  return q;
}

Eigen::Vector3d contact_slide(const kin::HandGeometry& hand, int finger, const FingerContact& at_a,
                              const kin::JointAngles& q_a, const Eigen::Isometry3d& object_a,
                              const kin::JointAngles& q_b, const Eigen::Isometry3d& object_b) {
  const Eigen::Isometry3d link_a = kin::link_pose(hand, finger, at_a.link, q_a);
  const Eigen::Isometry3d link_b = kin::link_pose(hand, finger, at_a.link, q_b);
  const Eigen::Vector3d& p = at_a.on_link;
  const Eigen::Vector3d as_link = link_b * (link_a.inverse() * p);
  const Eigen::Vector3d as_object = object_b * (object_a.inverse() * p);
  const Eigen::Vector3d normal = link_a.linear().col(1);  // the pad face's normal
  const Eigen::Vector3d relative = as_link - as_object;
  return relative - relative.dot(normal) * normal;
}

StepMotion step_motion(const ObjectPath& path, int steps) {
  StepMotion m;
  m.translation = path.translation_m / steps;
  const Eigen::Vector3d axis =
      path.rotation_rad != 0.0 ? path.rotation_axis.normalized() : Eigen::Vector3d::Zero();
  m.rotation = axis * (path.rotation_rad / steps);
  m.free_translation = complement(path.translation_m);
  m.free_rotation = complement(axis);
  return m;
}

Eigen::Isometry3d moved(const Eigen::Isometry3d& from, const Eigen::Vector3d& translation,
                        const Eigen::Vector3d& rotation) {
  Eigen::Isometry3d to = Eigen::Isometry3d::Identity();
  to.translation() = from.translation() + translation;
  const double angle = rotation.norm();
  to.linear() = angle > 0.0
                    ? Eigen::Matrix3d(Eigen::AngleAxisd(angle, rotation / angle) * from.linear())
                    : from.linear();
  return to;
}

RollingSolution solve_rolling_step(const ContactScene& scene, const Eigen::Isometry3d& object_a,
                                   const core::MotorCounts& touch_a,
                                   const std::array<FingerContact, kFingers>& contacts_a,
                                   std::int32_t spread_counts, const StepMotion& motion,
                                   const RollingGuess& guess, double target_m,
                                   const std::array<bool, kFingers>& wraps) {
  const StepProblem problem(scene, object_a, touch_a, contacts_a, spread_counts, motion, target_m,
                            wraps);
  const int n = problem.unknowns();
  Eigen::VectorXd x = problem.to_x(guess);
  Eigen::VectorXd r(kRows);
  problem.residuals(x, r);
  double cost = r.squaredNorm();
  Eigen::MatrixXd jac(kRows, n);
  Eigen::VectorXd trial_r(kRows);
  double lambda = 1e-4;
  for (int iteration = 0; iteration < kMaxIterations && cost > kConvergedCost; ++iteration) {
    problem.jacobian(x, r, jac);
    const Eigen::MatrixXd a = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool improved = false;
    double step_norm = 0.0;
    // Marquardt's damping scales with the diagonal, so badly scaled unknowns do not dominate;
    // the small constant keeps unknowns no residual depends on (rank loss) at their guess.
    while (!improved && lambda < 1e10) {
      Eigen::MatrixXd m = a;
      m.diagonal() += lambda * (a.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd delta = m.ldlt().solve(-g);
      const Eigen::VectorXd candidate = x + delta;
      problem.residuals(candidate, trial_r);
      const double candidate_cost = trial_r.squaredNorm();
      if (candidate_cost < cost) {
        improved = true;
        step_norm = delta.norm();
        x = candidate;
        r = trial_r;
        const double gain = cost - candidate_cost;
        cost = candidate_cost;
        lambda = std::max(lambda * 0.1, 1e-9);
        if (gain < 1e-12 + 1e-9 * cost) step_norm = 0.0;  // stalled at the noise floor
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || step_norm < 1e-7) break;
  }
  RollingSolution out;
  out.solved = problem.from_x(x);
  out.object_pose = problem.pose(out.solved);
  return out;
}

}  // namespace fingerbench::sim::detail
