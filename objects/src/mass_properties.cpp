#include "fingerbench/objects/mass_properties.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace fingerbench::objects {
namespace {

constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double cylinder_volume(double r, double h) { return kPi * r * r * h; }

Eigen::Matrix3d diagonal(double xx, double yy, double zz) {
  return Eigen::Vector3d(xx, yy, zz).asDiagonal();
}

// Capsule of radius r whose cylindrical part has length h along z. Each hemisphere (mass mh)
// has 2/5 mh r² about any axis through the centre of its flat face, its COM 3r/8 from that face
// and so, about a transverse axis through the capsule centre (parallel axis twice):
// mh (2/5 r² + h²/4 + 3 h r / 8).
Eigen::Matrix3d capsule_inertia(double r, double h, double mass_kg) {
  const double v_cyl = cylinder_volume(r, h);
  const double v_caps = sphere_volume(r);
  const double m_cyl = mass_kg * v_cyl / (v_cyl + v_caps);
  const double m_hemi = 0.5 * (mass_kg - m_cyl);
  const double axial = 0.5 * m_cyl * r * r + 2.0 * m_hemi * 0.4 * r * r;
  const double transverse = m_cyl * (3.0 * r * r + h * h) / 12.0 +
                            2.0 * m_hemi * (0.4 * r * r + 0.25 * h * h + 0.375 * h * r);
  return diagonal(transverse, transverse, axial);
}

}  // namespace

double volume_m3(const Primitive& p) {
  const Eigen::Vector3d& s = p.size;
  switch (p.kind) {
    case ShapeKind::Box:
      return s.x() * s.y() * s.z();
    case ShapeKind::Sphere:
      return sphere_volume(s.x());
    case ShapeKind::Cylinder:
      return cylinder_volume(s.x(), s.z());
    case ShapeKind::Capsule:
      return cylinder_volume(s.x(), s.z()) + sphere_volume(s.x());
  }
  throw std::logic_error("volume_m3: unknown shape kind");
}

Eigen::Matrix3d solid_inertia_kgm2(const Primitive& p, double mass_kg) {
  const Eigen::Vector3d& s = p.size;
  const double m = mass_kg;
  switch (p.kind) {
    case ShapeKind::Box: {
      const Eigen::Vector3d q = s.cwiseProduct(s);
      return diagonal(m * (q.y() + q.z()) / 12.0, m * (q.x() + q.z()) / 12.0,
                      m * (q.x() + q.y()) / 12.0);
    }
    case ShapeKind::Sphere: {
      const double i = 0.4 * m * s.x() * s.x();
      return diagonal(i, i, i);
    }
    case ShapeKind::Cylinder: {
      const double r = s.x();
      const double h = s.z();
      const double transverse = m * (3.0 * r * r + h * h) / 12.0;
      return diagonal(transverse, transverse, 0.5 * m * r * r);
    }
    case ShapeKind::Capsule:
      return capsule_inertia(s.x(), s.z(), m);
  }
  throw std::logic_error("solid_inertia_kgm2: unknown shape kind");
}

MassProperties solid_mass_properties(const Primitive& p, double density_kg_m3) {
  MassProperties out;
  out.mass_kg = density_kg_m3 * volume_m3(p);
  out.com_m = p.pose.translation();
  const Eigen::Matrix3d r = p.pose.linear();
  out.inertia_kgm2 = r * solid_inertia_kgm2(p, out.mass_kg) * r.transpose();
  return out;
}

MassProperties combine(std::span<const MassProperties> parts) {
  MassProperties out;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (const MassProperties& part : parts) {
    out.mass_kg += part.mass_kg;
    first_moment += part.mass_kg * part.com_m;
  }
  if (!(out.mass_kg > 0.0)) {
    throw std::invalid_argument("combine: total mass is not positive");
  }
  out.com_m = first_moment / out.mass_kg;
  for (const MassProperties& part : parts) {
    const Eigen::Vector3d d = part.com_m - out.com_m;
    out.inertia_kgm2 +=
        part.inertia_kgm2 +
        part.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

MassProperties scaled(const MassProperties& m, double factor) {
  return {m.mass_kg * factor, m.com_m, m.inertia_kgm2 * factor};
}

PrincipalInertia principal_inertia(const Eigen::Matrix3d& inertia_kgm2) {
  const Eigen::Matrix3d sym = 0.5 * (inertia_kgm2 + inertia_kgm2.transpose());
  PrincipalInertia out;
  const double scale = sym.diagonal().cwiseAbs().maxCoeff();
  const double off = std::max({std::abs(sym(0, 1)), std::abs(sym(0, 2)), std::abs(sym(1, 2))});
  if (off <= 1e-12 * scale) {  // already principal: keep the object axes exactly
    out.moments_kgm2 = sym.diagonal();
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sym);
  // Assign each object axis the eigenvector closest to it (largest |component|), greedily.
  std::array<bool, 3> used{false, false, false};
  for (int axis = 0; axis < 3; ++axis) {
    int best = -1;
    for (int k = 0; k < 3; ++k) {
      if (!used[static_cast<std::size_t>(k)] &&
          (best < 0 || std::abs(solver.eigenvectors()(axis, k)) >
                           std::abs(solver.eigenvectors()(axis, best)))) {
        best = k;
      }
    }
    used[static_cast<std::size_t>(best)] = true;
    Eigen::Vector3d v = solver.eigenvectors().col(best);
    if (v(axis) < 0.0) v = -v;
    out.axes.col(axis) = v;
    out.moments_kgm2(axis) = solver.eigenvalues()(best);
  }
  if (out.axes.determinant() < 0.0) out.axes.col(2) = -out.axes.col(2);
  return out;
}

bool satisfies_triangle_inequality(const Eigen::Vector3d& moments_kgm2, double relative_tolerance) {
  const double tol = relative_tolerance * moments_kgm2.cwiseAbs().sum();
  const double a = moments_kgm2.x();
  const double b = moments_kgm2.y();
  const double c = moments_kgm2.z();
  return a > 0.0 && b > 0.0 && c > 0.0 && a + b >= c - tol && a + c >= b - tol && b + c >= a - tol;
}

}  // namespace fingerbench::objects
