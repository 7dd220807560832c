#pragma once
/// \file first_contact.hpp
/// The seed's extra dissipation when two monomers touch for the first time (Paszun & Dominik
/// 2008, 2009), variant (A) of docs/first-contact.md and docs/contact-models.md: a fixed energy E_fc is
/// removed from the relative normal motion of the pair by an impulse along the contact normal,
/// so that linear and angular momentum are unchanged (the impulse acts along the line of
/// centres). With u = (v1 - v2).n_c (< 0 when approaching), reduced mass mu = m1 m2/(m1+m2):
/// \f[ \tfrac12\mu u'^2 = \max(0, \tfrac12\mu u^2 - E_{fc}), \quad
///     \Delta v_1 = \frac{\mu}{m_1}(u' - u) n_c,\ \Delta v_2 = -\frac{\mu}{m_2}(u'-u) n_c. \f]
/// E_fc = E_br(scaled) - 0.9355 F_c delta_c by default, so that a head-on pair sticks below
/// 1/2 mu v^2 = E_br(scaled), v ~ 1.48 m/s for quartz. See docs/first-contact.md.
#include <cmath>

#include "sand/core/vec3.hpp"

namespace sand::physics::first_contact {

struct Impulse {
  Vec3 dv1;          // velocity change of monomer 1 [cm/s]
  Vec3 dv2;          // velocity change of monomer 2 [cm/s]
  double dissipated; // [erg]
};

/// Equal masses m; nc points from 2 to 1. Nothing happens if the pair is not approaching.
[[nodiscard]] inline Impulse apply(const Vec3& v1, const Vec3& v2, const Vec3& nc, double m, double e_fc) {
  const double u = dot(v1 - v2, nc);
  if (u >= 0.0 || e_fc <= 0.0) return {{}, {}, 0.0};
  const double mu = 0.5 * m;
  const double k = 0.5 * mu * u * u;
  const double k_after = k > e_fc ? k - e_fc : 0.0;
  const double u_after = -std::sqrt(2.0 * k_after / mu);
  const double half = 0.5 * (u_after - u);
  return {half * nc, -half * nc, k - k_after};
}

/// Changes the kinetic energy of the relative normal motion of an equal-mass pair by -e [erg]
/// (e of either sign) with an impulse along nc, keeping the direction of that motion; if the
/// motion holds less than e it is stopped. Used for the event energies of contact_law.hpp.
[[nodiscard]] inline Impulse remove_normal_energy(const Vec3& v1, const Vec3& v2, const Vec3& nc, double m, double e) {
  const double u = dot(v1 - v2, nc);
  const double mu = 0.5 * m;
  const double k = 0.5 * mu * u * u;
  const double k_after = k > e ? k - e : 0.0;
  const double u_after = std::copysign(std::sqrt(2.0 * k_after / mu), u);
  const double half = 0.5 * (u_after - u);
  return {half * nc, -half * nc, k - k_after};
}

}  // namespace sand::physics::first_contact
