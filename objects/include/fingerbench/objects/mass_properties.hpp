#pragma once
// Mass properties of uniform primitives and of their sums (compounds, shells), by the textbook
// formulas and the parallel-axis theorem. All in SI: m, kg, kg·m².
//
// A compound's properties are the sum of its parts': M = Σ mᵢ, c = Σ mᵢ cᵢ / M and
// I_c = Σ (Rᵢ Iᵢ Rᵢᵀ + mᵢ (|dᵢ|² E − dᵢ dᵢᵀ)), dᵢ = cᵢ − c (parallel-axis theorem).
// A hollow shell is the outer solid plus its cavity with a negative mass (same density).
#include <span>

#include <Eigen/Core>

#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::objects {

struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();         // object frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about com_m, object-frame axes
};

double volume_m3(const Primitive& p);

// Inertia of a uniform solid primitive of mass `mass_kg` about its centre, in its own frame:
// box (a,b,c) Ixx = m(b²+c²)/12; sphere 2/5 m r²; cylinder (r,h along z) Izz = m r²/2,
// Ixx = m(3r²+h²)/12; capsule = cylinder + two hemispheres (see the .cpp).
Eigen::Matrix3d solid_inertia_kgm2(const Primitive& p, double mass_kg);

// A uniform solid primitive of the given density, placed at its pose in the object frame.
MassProperties solid_mass_properties(const Primitive& p, double density_kg_m3);

// The sum of bodies; a negative mass subtracts (a cavity). Throws std::invalid_argument when the
// total mass is not positive.
MassProperties combine(std::span<const MassProperties> parts);

// The body's properties with the mass scaled by `factor` (same COM; inertia scales with mass).
MassProperties scaled(const MassProperties& m, double factor);

struct PrincipalInertia {
  Eigen::Vector3d moments_kgm2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns, in the object frame, det = +1
};
// Diagonalises a symmetric inertia tensor. Axes are ordered and signed to be as close as possible
// to the object axes, so a symmetric object keeps identity axes and its x/y/z moments.
PrincipalInertia principal_inertia(const Eigen::Matrix3d& inertia_kgm2);

// Any physical rigid body has moments with Ia + Ib >= Ic for every permutation.
bool satisfies_triangle_inequality(const Eigen::Vector3d& moments_kgm2,
                                   double relative_tolerance = 1e-9);

}  // namespace fingerbench::objects
