#include "sand/physics/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"
#include "sand/physics/normal_jkr.hpp"
#include "sand/physics/system.hpp"

namespace sand::physics {
namespace {

ValidationResult make(std::string name, double measured, double expected, std::string unit, double tol,
                      bool absolute = false) {
  ValidationResult r;
  r.name = std::move(name);
  r.measured = measured;
  r.expected = expected;
  r.unit = std::move(unit);
  r.tolerance = tol;
  r.absolute = absolute;
  const double err = absolute ? std::abs(measured - expected) : std::abs(measured - expected) / std::abs(expected);
  r.pass = std::isfinite(measured) && err <= tol;
  return r;
}

/// The engine options of a validation run: one preset (with its family parameters) at one step.
EngineOptions engine_for(ContactModel model, const BreakCost& p, double dt_fraction) {
  EngineOptions eo;
  eo.model = model;
  eo.break_cost = p;
  eo.dt_fraction = dt_fraction;
  return eo;
}

/// Two monomers bonded at the JKR equilibrium along x, centred on the origin, for the
/// kinematically driven checks: the step is at most 0.01 t_c so that the prescribed motion
/// dominates the kicks dt/2 F/m of one step.
System driven_equilibrium_pair(const Material& m, double dt_fraction) {
  EngineOptions eo;
  eo.dt_fraction = std::min(dt_fraction, 0.01);
  System s(m, eo);
  const double half = 0.5 * (2.0 * m.radius - s.constants().delta_0);
  s.add_particle({-half, 0, 0});
  s.add_particle({half, 0, 0});
  s.bond_touching_pairs();
  return s;
}

}  // namespace

System make_collision(const Material& m, const EngineOptions& eo, std::size_t n, double v, double b,
                      std::uint64_t seed) {
  System s(m, eo);
  const DerivedConstants d = derive(m);
  Rng rng(Rng::mix(seed, 77));
  const std::vector<Vec3> a = random_tree_cluster(n, m.radius, d.delta_0, Rng::mix(seed, 1));
  const std::vector<Vec3> c = random_tree_cluster(n, m.radius, d.delta_0, Rng::mix(seed, 2));
  auto extent = [&](const std::vector<Vec3>& p, const Vec3& dir) {
    double lo = 1e300, hi = -1e300;
    for (const Vec3& x : p) lo = std::min(lo, dot(x, dir)), hi = std::max(hi, dot(x, dir));
    return std::pair{lo, hi};
  };
  const Quaternion qa = rng.rotation(), qc = rng.rotation();
  std::vector<Vec3> ra, rc;
  for (const Vec3& x : a) ra.push_back(rotate(qa, x));
  for (const Vec3& x : c) rc.push_back(rotate(qc, x));
  double radius = 0;
  for (const Vec3& x : ra) radius = std::max(radius, norm(x));
  const auto [alo, ahi] = extent(ra, {1, 0, 0});
  const auto [clo, chi] = extent(rc, {1, 0, 0});
  (void)alo;
  (void)chi;
  const double gap = 2.0 * m.radius + 0.5 * m.radius;
  const Vec3 shift{ahi - clo + gap, b * radius, 0};
  s.reserve(2 * n);
  for (const Vec3& x : ra) s.add_particle(x, {0.5 * v, 0, 0});
  for (const Vec3& x : rc) s.add_particle(x + shift, {-0.5 * v, 0, 0});
  s.bond_touching_pairs();
  return s;
}

nlohmann::json to_json(const ValidationResult& r) {
  nlohmann::json j{{"name", r.name},         {"measured", r.measured}, {"expected", r.expected},
                   {"unit", r.unit},         {"tolerance", r.tolerance},
                   {"tolerance_kind", r.absolute ? "absolute" : "relative"}, {"pass", r.pass}};
  if (!r.extra.is_null()) j["details"] = r.extra;
  return j;
}

const std::vector<std::string>& validation_names() {
  static const std::vector<std::string> names{"jkr",    "sticking", "rolling", "breaking",
                                              "energy", "momentum", "threads", "models"};
  return names;
}

std::vector<ValidationResult> run_validation(const std::string& name, const ValidationOptions& opt) {
  if (name == "jkr") return validate_jkr(opt);
  if (name == "sticking") return validate_sticking(opt);
  if (name == "rolling") return validate_rolling(opt);
  if (name == "breaking") return validate_breaking(opt);
  if (name == "models") return validate_models(opt);
  if (name == "energy") return validate_energy(opt);
  if (name == "momentum") return validate_momentum(opt);
  if (name == "threads") return validate_threads(opt);
  throw Error(fmt::format("validate: unknown validation '{}' (see sand validate --list)", name));
}

std::vector<Vec3> random_tree_cluster(std::size_t n, double radius, double overlap, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> p;
  p.reserve(n);
  if (n == 0) return p;
  p.push_back({0, 0, 0});
  const double bond = 2.0 * radius - overlap;
  const double clear2 = (2.02 * radius) * (2.02 * radius);
  while (p.size() < n) {
    const std::size_t k = static_cast<std::size_t>(rng.below(p.size()));
    const Vec3 cand = p[k] + bond * rng.unit_vector();
    bool ok = true;
    for (std::size_t i = 0; i < p.size() && ok; ++i)
      if (i != k && norm2(p[i] - cand) < clear2) ok = false;
    if (ok) p.push_back(cand);
  }
  Vec3 com{};
  for (const Vec3& x : p) com += x;
  com /= static_cast<double>(n);
  for (Vec3& x : p) x -= com;
  return p;
}

// ----------------------------------------------------------------------------------- jkr ---
std::vector<ValidationResult> validate_jkr(const ValidationOptions& opt) {
  const DerivedConstants d = derive(opt.material);
  const double ic = 1.0 / std::cbrt(6.0), sb = jkr::s_break();
  std::vector<ValidationResult> out;
  // Equilibrium: F(a0) = 0 at delta_0 = a0^2/(3R).
  const double s_eq = jkr::solve_s(d.delta_0 / d.delta_c, 1.2, ic, sb);
  out.push_back(make("jkr.equilibrium_force", d.F_c * jkr::force_scaled(s_eq), 0.0, "dyn", 1e-12 * d.F_c, true));
  out.push_back(make("jkr.equilibrium_contact_radius", d.a0 * s_eq * s_eq, d.a0, "cm", 1e-12));
  // Touching: delta = 0 at x = (2/3)^(2/3), F = -8/9 F_c.
  const double s0 = jkr::solve_s(0.0, 1.0, ic, sb);
  out.push_back(make("jkr.touching_force", d.F_c * jkr::force_scaled(s0), -8.0 / 9.0 * d.F_c, "dyn", 1e-12));
  // Force minimum: scan delta on the curve (golden section), expect -F_c at -0.4807 delta_c.
  auto force_at = [&](double dd) { return jkr::force_scaled(jkr::solve_s(dd, 1.0, ic, sb)); };
  double lo = -1.0, hi = 0.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 200; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (force_at(a) < force_at(b)) hi = b; else lo = a;
  }
  const double dmin = 0.5 * (lo + hi);
  // Analytic: x = 2^(-2/3), delta/delta_c = 6^(1/3) (2 x^2 - 4/3 x^(1/2)).
  const double xm = std::pow(2.0, -2.0 / 3.0);
  const double dmin_exact = std::cbrt(6.0) * (2.0 * xm * xm - 4.0 / 3.0 * std::sqrt(xm));
  out.push_back(make("jkr.force_minimum", d.F_c * force_at(dmin), -d.F_c, "dyn", 1e-9));
  out.push_back(make("jkr.force_minimum_overlap", dmin * d.delta_c, dmin_exact * d.delta_c, "cm", 1e-6));
  out.back().extra = {{"overlap_over_delta_c", dmin}};
  // Break point: at -delta_c the branch ends with F = -5/9 F_c.
  const double s_b = jkr::solve_s(-1.0 + 1e-13, 1.0, ic, sb);
  out.push_back(make("jkr.break_force", d.F_c * jkr::force_scaled(s_b), -5.0 / 9.0 * d.F_c, "dyn", 1e-6));
  // F_c = 3 pi gamma R.
  out.push_back(make("jkr.pull_off_force", d.F_c,
                     3.0 * std::numbers::pi * opt.material.surface_energy * 0.5 * opt.material.radius, "dyn", 1e-12));
  // Break energy from equilibrium, 1.5426 F_c delta_c (Wada et al. 2007 "1.54").
  out.push_back(make("jkr.break_energy", d.E_break_jkr, 1.5426 * d.F_c * d.delta_c, "erg", 1e-4));
  return out;
}

// ------------------------------------------------------------------------------ sticking ---
double pair_restitution(const Material& m, double v, ContactModel model, double dt_fraction, const BreakCost& p) {
  System s(m, engine_for(model, p, dt_fraction));
  const double r = m.radius;
  const DerivedConstants& d = s.constants();
  // Start a few steps of travel before touching.
  const double gap = std::max(0.1 * d.delta_c, 3.0 * v * s.dt());
  s.add_particle({-r - 0.5 * gap, 0, 0}, {0.5 * v, 0, 0});
  s.add_particle({r + 0.5 * gap, 0, 0}, {-0.5 * v, 0, 0});
  // A bound pair oscillates for ever (no damping): decide after 400 t_c in contact.
  const std::uint64_t max_steps = static_cast<std::uint64_t>(400.0 / dt_fraction) + 100;
  for (std::uint64_t k = 0; k < max_steps; k += 10) {
    s.run(10);
    if (s.contacts_broken() > s.breaks_refused()) {  // a break the model let happen
      s.run(5);  // free flight: forces are zero beyond the break distance
      return (s.velocities()[1].x - s.velocities()[0].x) / v;
    }
  }
  return 0.0;
}

double expected_sticking_energy(const DerivedConstants& d, ContactModel model, const BreakCost& p) {
  return model_expectations(model, d, p).sticking_energy;
}

double expected_separation_energy(const DerivedConstants& d, ContactModel model, const BreakCost& p) {
  return model_expectations(model, d, p).separation_energy;
}

double pair_sticking_velocity(const Material& m, ContactModel model, double dt_fraction, const BreakCost& p) {
  const DerivedConstants d = derive(m);
  const double guess = std::sqrt(4.0 * expected_sticking_energy(d, model, p) / d.mass);
  double lo = 0.5 * guess, hi = 2.0 * guess;
  if (pair_restitution(m, lo, model, dt_fraction, p) > 0.0 || pair_restitution(m, hi, model, dt_fraction, p) == 0.0)
    throw Error("validate sticking: threshold not bracketed in [0.5, 2] x the expected value");
  for (int it = 0; it < 30 && hi - lo > 1e-5 * guess; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (pair_restitution(m, mid, model, dt_fraction, p) > 0.0) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

bool pair_separates(const Material& m, double e, ContactModel model, double dt_fraction, const BreakCost& p) {
  System s(m, engine_for(model, p, dt_fraction));
  const DerivedConstants& d = s.constants();
  const double half = 0.5 * (2.0 * m.radius - d.delta_0);
  const double u = std::sqrt(2.0 * e / (0.5 * d.mass));  // relative speed, 1/2 mu u^2 = e
  s.add_particle({-half, 0, 0}, {-0.5 * u, 0, 0});
  s.add_particle({half, 0, 0}, {0.5 * u, 0, 0});
  s.bond_touching_pairs();
  // Long enough for a few refused breaks and returns; the pair is free once it has broken.
  s.run(static_cast<std::uint64_t>(400.0 / dt_fraction));
  return s.contact_count() == 0 && s.velocities()[1].x - s.velocities()[0].x > 0.0;
}

double pair_separation_energy(const Material& m, ContactModel model, double dt_fraction, const BreakCost& p) {
  const DerivedConstants d = derive(m);
  const double guess = expected_separation_energy(d, model, p);
  double lo = 0.5 * guess, hi = 2.0 * guess;
  if (pair_separates(m, lo, model, dt_fraction, p) || !pair_separates(m, hi, model, dt_fraction, p))
    throw Error("validate breaking: separation energy not bracketed in [0.5, 2] x the expected value");
  for (int it = 0; it < 30 && hi - lo > 1e-5 * guess; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (pair_separates(m, mid, model, dt_fraction, p)) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<ValidationResult> validate_sticking(const ValidationOptions& opt) {
  const DerivedConstants d = derive(opt.material);
  std::vector<ValidationResult> out;
  const double v = pair_sticking_velocity(opt.material, opt.model, opt.dt_fraction, opt.break_cost);
  const double expected = std::sqrt(4.0 * expected_sticking_energy(d, opt.model, opt.break_cost) / d.mass);
  out.push_back(make(fmt::format("sticking.velocity[{}]", describe(opt.model, opt.break_cost)), v, expected, "cm/s",
                     contact_model_info(opt.model).sticking_tolerance));
  nlohmann::json curve = nlohmann::json::array();
  for (double vm : {0.05, 0.1, 0.13, 0.14, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 3.0, 5.0, 10.0}) {
    curve.push_back({{"v", vm * 100.0},
                     {"restitution", pair_restitution(opt.material, vm * 100.0, opt.model, opt.dt_fraction, opt.break_cost)}});
  }
  out.back().extra = {{"model", describe(opt.model, opt.break_cost)},
                      {"dt_over_t_c", opt.dt_fraction},
                      {"restitution_curve", curve},
                      {"units", "v in cm/s"}};
  return out;
}

std::vector<ValidationResult> validate_models(const ValidationOptions& opt) {
  const DerivedConstants d = derive(opt.material);
  std::vector<ValidationResult> out;
  // Every row of the registry at each of its parameter points (a family's ends and inside),
  // against the values the row claims.
  for (const ContactModelInfo& info : contact_models()) {
    for (const BreakCost& p : info.validated) {
      const std::string label = describe(info.model, p);
      const double v = pair_sticking_velocity(opt.material, info.model, opt.dt_fraction, p);
      out.push_back(make(fmt::format("models.sticking_velocity[{}]", label), v,
                         std::sqrt(4.0 * expected_sticking_energy(d, info.model, p) / d.mass), "cm/s",
                         info.sticking_tolerance));
      const double e = pair_separation_energy(opt.material, info.model, opt.dt_fraction, p);
      out.push_back(make(fmt::format("models.separation_energy[{}]", label), e,
                         expected_separation_energy(d, info.model, p), "erg", 0.02));
      out.back().extra = {{"over_E_br", e / d.E_br}};
    }
  }
  return out;
}

// ------------------------------------------------------------------------------- rolling ---
std::vector<ValidationResult> validate_rolling(const ValidationOptions& opt) {
  System s = driven_equilibrium_pair(opt.material, opt.dt_fraction);
  const DerivedConstants& d = s.constants();
  const double dist = 2.0 * opt.material.radius - d.delta_0;
  // Monomer 1 orbits monomer 0 about z at rate Omega with spin 2 Omega (no sliding) until it
  // has turned by 90 degrees about its own centre (orbit angle 45 degrees).
  const double turn = 0.5 * std::numbers::pi;
  const std::uint64_t steps = 40000;
  const double omega = 0.5 * turn / (static_cast<double>(steps) * s.dt());
  for (std::uint64_t k = 0; k < steps; ++k) {
    const Vec3 rel = s.positions()[1] - s.positions()[0];
    const double rn = norm(rel);
    // Tangential orbit plus a radial term that holds the centre distance at equilibrium.
    const Vec3 vt = cross(Vec3{0, 0, omega}, rel);
    const Vec3 vr = ((dist - rn) / (rn * s.dt())) * rel;
    s.set_velocity(0, {});
    s.set_angular_velocity(0, {});
    s.set_velocity(1, vt + vr);
    s.set_angular_velocity(1, {0, 0, 2.0 * omega});
    s.step();
  }
  const EnergyBudget e = s.energy();
  std::vector<ValidationResult> out;
  out.push_back(make("rolling.energy_90deg", e.dissipated_rolling, d.E_roll, "erg", 0.05));
  out.back().extra = {{"dissipated_sliding", e.dissipated_sliding},
                      {"dissipated_twisting", e.dissipated_twisting},
                      {"steps", steps},
                      {"contact_kept", s.contact_count() == 1}};
  return out;
}

// ------------------------------------------------------------------------------ breaking ---
std::vector<ValidationResult> validate_breaking(const ValidationOptions& opt) {
  System s = driven_equilibrium_pair(opt.material, opt.dt_fraction);
  const DerivedConstants& d = s.constants();
  // Pull at a constant relative speed u, slow against the contact's own response time.
  const double travel = (d.delta_0 + d.delta_c) * 1.05;
  const double u = 200.0 * d.F_c * s.dt() / d.mass;  // relative pull speed [cm/s]
  const std::uint64_t steps_planned = static_cast<std::uint64_t>(travel / (u * s.dt())) + 1;
  double injected = 0.0, f_min = 0.0;
  std::uint64_t k = 0;
  auto ke = [&] {
    const auto v = s.velocities();
    return 0.5 * d.mass * (norm2(v[0]) + norm2(v[1]));
  };
  for (; k < 2 * steps_planned && s.contacts_broken() == 0; ++k) {
    const double before = ke();
    s.set_velocity(0, {-0.5 * u, 0, 0});
    s.set_velocity(1, {0.5 * u, 0, 0});
    injected += ke() - before;
    s.step();
    // Mean contact force over the step from the velocity change of monomer 1 (+x side).
    const double f = d.mass * (s.velocities()[1].x - 0.5 * u) / s.dt();
    f_min = std::min(f_min, f);
  }
  const double work = injected - ke();  // energy the contact absorbed until it broke
  std::vector<ValidationResult> out;
  out.push_back(make("breaking.work", work, 1.5426 * d.F_c * d.delta_c, "erg", 0.01));
  out.back().extra = {{"work_over_Fc_delta_c", work / (d.F_c * d.delta_c)}, {"steps", k}};
  out.push_back(make("breaking.pull_off_force", -f_min, d.F_c, "dyn", 0.01));
  // What the model charges for breaking a contact at rest, from the dynamics: the least kinetic
  // energy that separates a bonded pair, against the registry's claim (JKR 1.5426 F_c delta_c;
  // break-scaled E_br).
  const double e_sep = pair_separation_energy(opt.material, opt.model, opt.dt_fraction, opt.break_cost);
  out.push_back(make(fmt::format("breaking.separation_energy[{}]", describe(opt.model, opt.break_cost)), e_sep,
                     expected_separation_energy(d, opt.model, opt.break_cost), "erg", 0.02));
  out.back().extra = {{"model", describe(opt.model, opt.break_cost)}, {"over_E_br", e_sep / d.E_br}};
  return out;
}

// -------------------------------------------------------------------------------- energy ---
std::vector<ValidationResult> validate_energy(const ValidationOptions& opt) {
  std::vector<ValidationResult> out;
  const Material& m = opt.material;
  const DerivedConstants d = derive(m);
  // Drift measure: |mean E over the last 10% - mean E over the first 10%| / E_kin(0), the
  // energy sampled every 5 steps. Velocity Verlet's energy error oscillates with an amplitude
  // of order (omega dt)^2 (1e-3 at dt = 0.05 t_c); the mean over many periods must not move.
  auto drift_run = [&](System& s, std::uint64_t n, double ke0, double& fmax) {
    const std::uint64_t window = n / 10, sample = 5;
    double first = 0, last = 0;
    std::uint64_t nf = 0, nl = 0;
    const double e0 = s.energy().total();
    fmax = 0;
    for (std::uint64_t k = 0; k < n; k += sample) {
      s.run(sample);
      const double e = s.energy().total();
      fmax = std::max(fmax, std::abs(e - e0) / ke0);
      if (k < window) first += e, ++nf;
      if (k >= n - window) last += e, ++nl;
    }
    return std::abs(last / static_cast<double>(nl) - first / static_cast<double>(nf)) / ke0;
  };
  EngineOptions elastic;
  elastic.dt_fraction = 0.05;
  elastic.inelastic = false;
  elastic.breaking = false;
  elastic.model = ContactModel::jkr;
  {
    // A dimer, compressed out of equilibrium, spinning and tumbling: normal, rolling, sliding
    // and twisting springs all oscillate.
    System s(m, elastic);
    const double dist = 2.0 * m.radius - d.delta_0 - 0.3 * d.delta_c;
    s.add_particle({0, 0, 0}, {0, 1.0, 0.3}, {2e4, 5e4, -1e4});
    s.add_particle({dist, 0, 0}, {0, -1.0, 0.2}, {-3e4, 1e4, 4e4});
    s.bond_touching_pairs();
    const double ke0 = s.energy().kinetic();
    double fmax = 0;
    const double drift = drift_run(s, opt.energy_steps, ke0, fmax);
    out.push_back(make("energy.drift_dimer", drift, 0.0, "relative to initial kinetic energy", 1e-6, true));
    out.back().extra = {{"steps", opt.energy_steps}, {"dt_over_t_c", elastic.dt_fraction},
                        {"max_fluctuation_over_ke0", fmax}, {"contact_kept", s.contact_count() == 1},
                        {"definition", "|mean E(last 10%) - mean E(first 10%)| / E_kin(0)"}};
  }
  {
    // A vibrating 100-monomer tree cluster (many coupled modes, so the error of Verlet
    // wanders between modes; the bound is looser).
    System s(m, elastic);
    Rng rng(Rng::mix(opt.seed, 5));
    for (const Vec3& x : random_tree_cluster(opt.cluster_size, m.radius, d.delta_0, opt.seed)) {
      const double vs = 2.0;  // cm/s
      s.add_particle(x, vs * rng.unit_vector(), (vs / m.radius) * rng.unit_vector());
    }
    s.bond_touching_pairs();
    const Vec3 p = s.momentum() / (d.mass * static_cast<double>(s.size()));
    for (std::size_t i = 0; i < s.size(); ++i) s.set_velocity(i, s.velocities()[i] - p);
    const double ke0 = s.energy().kinetic();
    double fmax = 0;
    const double drift = drift_run(s, opt.energy_steps, ke0, fmax);
    out.push_back(make("energy.drift_cluster", drift, 0.0, "relative to initial kinetic energy", 1e-4, true));
    out.back().extra = {{"steps", opt.energy_steps}, {"monomers", s.size()}, {"dt_over_t_c", elastic.dt_fraction},
                        {"max_fluctuation_over_ke0", fmax}, {"contacts", s.contact_count()},
                        {"definition", "|mean E(last 10%) - mean E(first 10%)| / E_kin(0)"}};
  }
  for (double frac : {opt.dt_fraction, 0.5 * opt.dt_fraction}) {
    // Budget of a collision with every channel on.
    EngineOptions eo;
    eo.dt_fraction = frac;
    System s = make_collision(m, eo, opt.cluster_size / 2, 200.0, 0.3, opt.seed);
    const EnergyBudget e0 = s.energy();
    const double ke0 = e0.kinetic();
    s.run(static_cast<std::uint64_t>(600.0 / frac));
    const EnergyBudget e = s.energy();
    // Relative to the dissipated energy (to the initial kinetic energy if the bodies missed).
    // Over seeds 1-6 the residual is 0.8-2.1% at 0.1 t_c and 0.13-0.46% at 0.05 t_c.
    const double scale = e.dissipated() > 0.0 ? e.dissipated() : ke0;
    const double residual = std::abs(e.total() - e0.total()) / scale;
    out.push_back(make(fmt::format("energy.budget_closure_dt{:.3g}", frac), residual, 0.0,
                       "relative to the dissipated energy", frac > 0.07 ? 3e-2 : 1e-2, true));
    out.back().extra = {{"kinetic0", ke0},
                        {"kinetic", e.kinetic()},
                        {"elastic", e.elastic()},
                        {"dissipated_rolling", e.dissipated_rolling},
                        {"dissipated_sliding", e.dissipated_sliding},
                        {"dissipated_twisting", e.dissipated_twisting},
                        {"dissipated_breaking", e.dissipated_breaking},
                        {"dissipated_first_contact", e.dissipated_first_contact},
                        {"contacts_made", s.contacts_made()},
                        {"contacts_broken", s.contacts_broken()},
                        {"relative_speed", 200.0}};
  }
  return out;
}

// ------------------------------------------------------------------------------ momentum ---
std::vector<ValidationResult> validate_momentum(const ValidationOptions& opt) {
  const EngineOptions eo = engine_for(opt.model, opt.break_cost, opt.dt_fraction);
  const double v = 200.0;
  System s = make_collision(opt.material, eo, opt.cluster_size / 2, v, 0.4, opt.seed);
  // Give the bodies spin too.
  for (std::size_t i = 0; i < s.size(); ++i) s.set_angular_velocity(i, {1e4, -2e4, 3e4});
  const Vec3 p0 = s.momentum(), l0 = s.angular_momentum();
  s.run(static_cast<std::uint64_t>(600.0 / opt.dt_fraction));
  const double mass = s.constants().mass * static_cast<double>(s.size());
  double extent = 0;
  for (const Vec3& x : s.positions()) extent = std::max(extent, norm(x));
  const double p_scale = mass * v, l_scale = mass * v * extent;
  std::vector<ValidationResult> out;
  out.push_back(make("momentum.linear", norm(s.momentum() - p0) / p_scale, 0.0, "relative to M v", 1e-12, true));
  out.push_back(make("momentum.angular", norm(s.angular_momentum() - l0) / l_scale, 0.0, "relative to M v R", 1e-12, true));
  out.back().extra = {{"contacts_made", s.contacts_made()}, {"contacts_broken", s.contacts_broken()}};
  return out;
}

// ------------------------------------------------------------------------------- threads ---
std::vector<ValidationResult> validate_threads(const ValidationOptions& opt) {
  auto run = [&](int threads) {
    EngineOptions eo = engine_for(opt.model, opt.break_cost, opt.dt_fraction);
    eo.threads = threads;
    System s = make_collision(opt.material, eo, opt.cluster_size / 2, 200.0, 0.3, opt.seed);
    s.run(static_cast<std::uint64_t>(200.0 / opt.dt_fraction));
    return std::pair{std::vector<Vec3>(s.positions().begin(), s.positions().end()), s.energy().total()};
  };
  const auto [x1, e1] = run(1);
  const auto [xn, en] = run(opt.threads);
  double maxdiff = 0;
  bool identical = x1.size() == xn.size() && std::memcmp(x1.data(), xn.data(), x1.size() * sizeof(Vec3)) == 0;
  for (std::size_t i = 0; i < std::min(x1.size(), xn.size()); ++i) maxdiff = std::max(maxdiff, norm(x1[i] - xn[i]));
  std::vector<ValidationResult> out;
  out.push_back(make("threads.max_position_difference", maxdiff, 0.0, "cm", 0.0, true));
  out.back().pass = out.back().pass && identical && e1 == en;
  out.back().extra = {{"threads", opt.threads}, {"bitwise_identical", identical}, {"energy_identical", e1 == en}};
  return out;
}

}  // namespace sand::physics
