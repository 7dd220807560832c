#include "sand/collision/setup.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/contacts.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/collision/fragments.hpp"
#include "sand/core/cell_grid.hpp"
#include "sand/core/error.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/core/rng.hpp"

namespace sand::collision {
namespace {

Vec3 centre_of(std::span<const Vec3> x) {
  Vec3 c;
  for (const auto& p : x) c += p;
  return c / static_cast<double>(x.size());
}

std::vector<Vec3> rotated_about_centre(std::span<const Vec3> x, const Quaternion& q) {
  const Vec3 c = centre_of(x);
  std::vector<Vec3> out;
  out.reserve(x.size());
  for (const auto& p : x) out.push_back(rotate(q, p - c));
  return out;
}

}  // namespace

aggregate::Aggregate load_source(const AggregateSource& source, const Material& material, std::uint64_t seed,
                                 std::uint64_t salt) {
  aggregate::Aggregate agg;
  if (source.monomers) {
    agg = *source.monomers;
    if (std::abs(agg.monomer_radius - material.radius) > 1e-6 * material.radius) {
      throw Error("collide: monomer radius of an aggregate (" + std::to_string(agg.monomer_radius) +
                  " cm) differs from the material's radius (" + std::to_string(material.radius) +
                  " cm); use a material with that radius");
    }
  } else if (!source.file.empty()) {
    agg = aggregate::read_xyz(source.file);
    if (std::abs(agg.monomer_radius - material.radius) > 1e-6 * material.radius) {
      throw Error("collide: monomer radius in '" + source.file + "' (" + std::to_string(agg.monomer_radius) +
                  " cm) differs from the material's radius (" + std::to_string(material.radius) +
                  " cm); use a material with that radius");
    }
    // One connected piece (docs/file-format.md): near-contacts of files written with few digits
    // are closed, with a warning; separate pieces are refused.
    const aggregate::SnapReport snap = aggregate::snap_near_contacts(agg, kSnapTolerance, kBondTolerance);
    if (snap.components > 1)
      throw Error(fmt::format("collide: aggregate file '{}' holds {} separate pieces (monomers touch when their centres "
                              "are within 2a (1 + {:g})); a collision needs one connected aggregate",
                              source.file, snap.components, kSnapTolerance));
    if (!snap.converged)
      throw Error(fmt::format("collide: aggregate file '{}': could not close its {} near-contacts (gaps up to {:.3g} of "
                              "2a); write the file with more digits",
                              source.file, snap.snapped, snap.largest_gap));
    if (snap.snapped > 0)
      std::fprintf(stderr, "sand: warning: %s: closed %zu near-contact(s) with gaps up to %.3g of a diameter "
                           "(below %g) to touching\n",
                   source.file.c_str(), snap.snapped, snap.largest_gap, kSnapTolerance);
  } else {
    aggregate::GeneratorSpec g = source.generator;
    g.monomer_radius = material.radius;
    if (g.seed == 0) g.seed = Rng::mix(seed, salt);
    agg = aggregate::generate(g);
  }
  if (agg.size() == 0) throw Error("collide: an aggregate has no monomers");
  return agg;
}

double touching_separation(std::span<const Vec3> projectile, std::span<const Vec3> target, double b, double radius) {
  // Pair (i, j) first touches when the x-distance of the centres has shrunk to
  // sqrt((2r)^2 - d_perp^2); the aggregates touch at the largest such separation. Only pairs
  // closer than 2r across the line of flight count: a grid of the target's (y, z) finds them
  // in O(N) (the maximum is the same whatever the order of the pairs).
  const double contact2 = 4.0 * radius * radius;
  CellGrid across(2.0 * radius);
  across.reserve(target.size());
  for (std::uint32_t j = 0; j < target.size(); ++j) across.insert(j, Vec3{0.0, target[j].y, target[j].z});
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : projectile) {
    across.for_each_near(Vec3{0.0, p.y + b, p.z}, [&](std::uint32_t j) {
      const Vec3& t = target[j];
      const double dy = p.y + b - t.y, dz = p.z - t.z;
      const double perp2 = dy * dy + dz * dz;
      if (perp2 >= contact2) return;
      best = std::max(best, std::sqrt(contact2 - perp2) + p.x - t.x);
    });
  }
  return std::isfinite(best) ? best : -1.0;
}

std::size_t place_contacts_at_equilibrium(std::vector<Vec3>& x, double radius, double delta_0) {
  const std::size_t n = x.size();
  if (n < 2) return 0;
  const double reach = 2.0 * radius * (1.0 + kBondTolerance);
  CellGrid grid(reach);
  grid.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) grid.insert(i, x[i]);
  std::vector<std::vector<std::uint32_t>> adjacent(n);
  std::size_t contacts = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    grid.for_each_near(x[i], [&](std::uint32_t j) {
      if (j <= i || norm(x[i] - x[j]) >= reach) return;
      adjacent[i].push_back(j);
      adjacent[j].push_back(i);
      ++contacts;
    });
  if (contacts != n - 1) return 0;  // not a tree (loops, or several pieces): the relaxation's job
  // Breadth-first from monomer 0: a child moves with its parent's shift plus delta_0 along the
  // bond towards the parent, so every bond ends at 2a - delta_0 and nothing else in its subtree moves
  // relative to it.
  std::vector<Vec3> shift(n);
  std::vector<char> seen(n, 0);
  std::vector<std::uint32_t> queue{0};
  seen[0] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t p = queue[head];
    for (std::uint32_t c : adjacent[p]) {
      if (seen[c]) continue;
      seen[c] = 1;
      const Vec3 towards_parent = x[p] - x[c];
      shift[c] = shift[p] + towards_parent * (delta_0 / norm(towards_parent));
      queue.push_back(c);
    }
  }
  if (queue.size() != n) return 0;
  std::vector<Vec3> moved(n);
  for (std::size_t i = 0; i < n; ++i) moved[i] = x[i] + shift[i];
  // The shifts add up along paths, so a pair that was just out of contact (a gap below a few
  // delta_0 / 2a = 1.6e-4 for quartz) can end inside the bonding reach. The set-up bonds it: a
  // loop closes, as the dynamic pull-in would have closed it, with a small residual force that
  // the relaxation takes out.
  x = std::move(moved);
  return n - 1;
}

namespace {

/// The aggregates of a spec, measured and oriented from the collision seed, and where they touch.
struct Oriented {
  aggregate::Aggregate a, b;
  aggregate::Structure sa, sb;
  std::vector<Vec3> pa, pb;  // rotated about their centres
  double b_max = 0, impact_parameter = 0, x_touch = -1;
};

Oriented orient(const CollisionSpec& spec) {
  Oriented o;
  const Material& mat = spec.material;
  o.a = load_source(spec.projectile, mat, spec.seed, 1);
  o.b = load_source(spec.target, mat, spec.seed, 2);
  const double delta_0 = derive(mat).delta_0;
  place_contacts_at_equilibrium(o.a.positions, mat.radius, delta_0);
  place_contacts_at_equilibrium(o.b.positions, mat.radius, delta_0);
  aggregate::MeasureOptions mo;
  o.sa = aggregate::measure(o.a, mo);
  o.sb = aggregate::measure(o.b, mo);
  // Uniformly random orientations from the collision seed.
  Rng rng(Rng::mix(spec.seed, 100));
  o.pa = rotated_about_centre(o.a.positions, rng.rotation());
  o.pb = rotated_about_centre(o.b.positions, rng.rotation());
  o.b_max = o.sa.r_out + o.sb.r_out;
  o.impact_parameter = spec.b_frac * o.b_max;
  o.x_touch = touching_separation(o.pa, o.pb, o.impact_parameter, mat.radius);
  return o;
}

}  // namespace

Geometry geometry(const CollisionSpec& spec) {
  const Oriented o = orient(spec);
  Geometry g;
  g.n1 = o.a.size();
  g.n2 = o.b.size();
  g.phi1 = o.sa.phi_sigma;
  g.phi2 = o.sb.phi_sigma;
  g.r_out1 = o.sa.r_out;
  g.r_out2 = o.sb.r_out;
  g.b_max = o.b_max;
  g.impact_parameter = o.impact_parameter;
  g.will_touch = o.x_touch > 0.0;
  return g;
}

void require_whole(std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts, std::size_t n1, std::size_t n2,
                   const CollisionSpec& spec) {
  const std::vector<int> labels = connected_components(n1 + n2, contacts);
  for (int which = 0; which < 2; ++which) {
    const std::size_t lo = which == 0 ? 0 : n1, hi = which == 0 ? n1 : n1 + n2;
    std::map<int, std::size_t> sizes;
    for (std::size_t i = lo; i < hi; ++i) ++sizes[labels[i]];
    if (sizes.size() <= 1) continue;
    std::vector<std::size_t> v;
    for (const auto& [label, n] : sizes) v.push_back(n);
    std::sort(v.rbegin(), v.rend());
    const AggregateSource& src = which == 0 ? spec.projectile : spec.target;
    const std::string name = !src.file.empty() ? "'" + src.file + "'"
                             : src.monomers    ? std::string("the given monomers")
                                               : fmt::format("{} n={} seed={}", src.generator.method, src.generator.n,
                                                             src.generator.seed);
    throw Error(fmt::format("collide: set-up: the {} ({}) split into {} pieces of {} monomers while its contacts "
                            "relaxed to the JKR equilibrium (collision seed {}); no collision was run",
                            which == 0 ? "projectile" : "target", name, v.size(), fmt::join(v, ", "), spec.seed));
  }
}

SetUp set_up(const CollisionSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  SetUp set;
  const Material& mat = spec.material;
  const DerivedConstants dc = derive(mat);
  const double r = mat.radius;
  Oriented o = orient(spec);
  set.n1 = o.a.size();
  set.n2 = o.b.size();
  set.projectile_structure = o.sa;
  set.target_structure = o.sb;
  const std::vector<Vec3>& pa = o.pa;
  const std::vector<Vec3>& pb = o.pb;
  set.b_max = o.b_max;
  set.impact_parameter = o.impact_parameter;
  const double x_touch = o.x_touch;
  set.will_touch = x_touch > 0.0;
  const double gap = 0.02 * r;  // just out of contact
  const double separation = set.will_touch ? x_touch + gap : set.b_max + gap;

  // The two aggregates as they are at first touch: the reference shape for the classification.
  {
    std::vector<Vec3> joined;
    joined.reserve(set.n1 + set.n2);
    const double xt = set.will_touch ? x_touch : separation;
    for (const auto& p : pa) joined.push_back(p + Vec3{-xt, set.impact_parameter, 0.0});
    for (const auto& p : pb) joined.push_back(p);
    aggregate::Aggregate both;
    both.positions = joined;
    both.monomer_radius = r;
    aggregate::MeasureOptions m2;
    m2.orientations = set.measure_orientations;
    set.touching_shape.phi_sigma = aggregate::measure(both, m2).phi_sigma;
    set.touching_shape.gyration = gyration_eigenvalues(joined);
  }

  // Centre-of-mass frame: projectile at -X m2/M, target at +X m1/M (equal monomers).
  const double m1 = static_cast<double>(set.n1), m2 = static_cast<double>(set.n2), mt = m1 + m2;
  const Vec3 c1{-separation * m2 / mt, set.impact_parameter * m2 / mt, 0.0};
  const Vec3 c2{separation * m1 / mt, -set.impact_parameter * m1 / mt, 0.0};
  set.start_positions.reserve(set.n1 + set.n2);
  for (const auto& p : pa) set.start_positions.push_back(p + c1);
  for (const auto& p : pb) set.start_positions.push_back(p + c2);

  set.prepare_seconds = since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  set.system = std::make_unique<physics::System>(mat, spec.engine);
  physics::System& sys = *set.system;
  sys.reserve(set.start_positions.size());
  for (const auto& p : set.start_positions) sys.add_particle(p);
  sys.bond_touching_pairs(kBondTolerance);

  // Relax what is not yet at the JKR equilibrium: a tree aggregate's bonds were placed there
  // (place_contacts_at_equilibrium), so this is the loops' and the files' pull-in from touching
  // distance. Releasing that energy dynamically is what broke weak contacts (issue 22): a hub
  // monomer pulled in by its other bonds drags a heavy branch hanging on one bond, and the bond
  // carries the branch's inertia (light drag) or its drag (heavy drag) beyond F_c, so no drag
  // rate is safe for every aggregate; require_whole below refuses what still splits. Damped at
  // 1/t_c (close to critical for a pair's normal mode) until the kinetic energy is negligible
  // against the contact energy scale, so that no stored elastic energy heats the collision.
  const double kinetic_floor = 1e-6 * static_cast<double>(set.n1 + set.n2) * dc.F_c * dc.delta_c;
  sys.set_relaxation_damping(1.0 / dc.t_c);
  const std::uint64_t chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(50.0 * dc.t_c / sys.dt()));
  const std::uint64_t max_relax = 40 * chunk;  // 2000 t_c
  while (set.relax_steps < max_relax) {
    sys.run(chunk);
    set.relax_steps += chunk;
    if (set.relax_steps >= 4 * chunk && sys.energy().kinetic() < kinetic_floor) break;
  }
  // Each aggregate must still be one piece: a split here would be an outcome nobody asked for.
  require_whole(sys.contacts(), set.n1, set.n2, spec);
  sys.set_relaxation_damping(0.0);
  set.relax_time = sys.time();

  // Approach velocities: zero total momentum, relative velocity v along +x.
  const Vec3 v1{spec.velocity * m2 / mt, 0.0, 0.0};
  const Vec3 v2{-spec.velocity * m1 / mt, 0.0, 0.0};
  for (std::size_t i = 0; i < set.n1 + set.n2; ++i) {
    sys.set_velocity(i, i < set.n1 ? v1 : v2);
    sys.set_angular_velocity(i, Vec3{});
  }
  sys.reset_dissipation_counters();
  set.relax_seconds = since(t1);
  return set;
}

}  // namespace sand::collision
