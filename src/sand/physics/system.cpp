// The engine's public face (system.hpp): construction and its option checks, the particles,
// run() (the thread team and the choice of mode), and the read-outs in the caller's order.
// The engine's inside is System::Impl (system_impl.hpp), whose parts live in system_pairs.cpp
// (the pair list), system_step.cpp (the integrator), system_balance.cpp (the load balance) and
// system_domain.cpp (the domain mode); the contact physics is in contact_law.hpp.
#include "sand/physics/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/physics/system_impl.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sand::physics {

System::System(const Material& material, const EngineOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  material.validate();
  s.material = material;
  s.dc = derive(material);
  s.opt = options;
  if (contact_model_info(options.model).family) check_break_cost(options.break_cost, "engine");
  s.model = model_energies(options.model, s.dc, options.break_cost);
  if (options.threads < 1) throw Error(fmt::format("engine: threads must be >= 1, got {}", options.threads));
  if (!std::isfinite(options.dt) || options.dt < 0.0)
    throw Error(fmt::format("engine: dt must be >= 0 (0 = automatic), got {}", options.dt));
  if (!std::isfinite(options.dt_fraction) || options.dt_fraction <= 0.0)
    throw Error(fmt::format("engine: dt_fraction must be positive, got {}", options.dt_fraction));
  if (!std::isfinite(options.viscoelastic_tvis) || options.viscoelastic_tvis < 0.0)
    throw Error(fmt::format("engine: viscoelastic_tvis must be >= 0, got {}", options.viscoelastic_tvis));
  for (const auto& [name, value] : {std::pair{"rolling_modifier", options.rolling_modifier},
                                    std::pair{"sliding_modifier", options.sliding_modifier},
                                    std::pair{"twisting_modifier", options.twisting_modifier}})
    if (!std::isfinite(value) || value <= 0.0) throw Error(fmt::format("engine: {} must be positive, got {}", name, value));
  s.threads = options.threads;
  s.loop_ticks.assign(static_cast<std::size_t>(options.threads), Impl::ThreadClock{});
  s.work_share.assign(static_cast<std::size_t>(options.threads), 1.0 / options.threads);
  const DerivedConstants& d = s.dc;
  s.mass = d.mass;
  s.inertia = d.moment_of_inertia;
  s.inv_mass = 1.0 / d.mass;
  s.inv_inertia = 1.0 / d.moment_of_inertia;
  const double k_s = d.k_s * options.sliding_modifier;
  const double dt_max = 0.05 * 2.0 * std::numbers::pi * std::sqrt(d.mass / k_s);
  s.dt = options.dt > 0.0 ? options.dt : options.dt_fraction * d.t_c;
  if (s.dt > dt_max)
    throw Error(fmt::format("engine: time step {:.4g} s exceeds the stability limit {:.4g} s (0.05 * 2 pi sqrt(m0/k_s))",
                            s.dt, dt_max));
  s.cp = contact_params(material, d, d.k_r * options.rolling_modifier, k_s, d.k_t * options.twisting_modifier,
                        2.0 * d.e_star * options.viscoelastic_tvis, s.dt, options.inelastic, options.breaking);
  s.skin = 0.1 * material.radius;
  s.cutoff = 2.0 * material.radius + d.delta_c + s.skin;
}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

void System::reserve(std::size_t n) {
  Impl& s = *impl_;
  s.x.reserve(n), s.v.reserve(n), s.w.reserve(n), s.f.reserve(n), s.t.reserve(n);
}

std::size_t System::add_particle(const Vec3& x, const Vec3& v, const Vec3& omega) {
  Impl& s = *impl_;
  if (!is_finite(x) || !is_finite(v) || !is_finite(omega))
    throw Error(fmt::format("engine: add_particle: non-finite position, velocity or spin for particle {}", s.x.size()));
  if (s.x.size() >= std::numeric_limits<std::uint32_t>::max() / 2) throw Error("engine: too many particles");
  s.x.push_back(x);
  s.v.push_back(v);
  s.w.push_back(omega);
  s.f.push_back({});
  s.t.push_back({});
  const auto index = static_cast<std::uint32_t>(s.x.size() - 1);
  s.order.push_back(index);
  s.slot.push_back(index);
  s.order_dirty = true;
  s.ext_valid = false;
  s.list_valid = false;
  s.forces_valid = false;
  return index;
}

std::size_t System::size() const { return impl_->x.size(); }

std::size_t System::bond_touching_pairs(double relative_tolerance) {
  Impl& s = *impl_;
  if (!std::isfinite(relative_tolerance) || relative_tolerance < 0.0)
    throw Error(fmt::format("engine: bond_touching_pairs: relative_tolerance must be >= 0, got {}", relative_tolerance));
  const double reach = 2.0 * s.material.radius * (1.0 + relative_tolerance);
  const double saved = s.cutoff;
  s.cutoff = std::max(s.cutoff, reach * (1.0 + 1e-12));
  s.rebuild_list();
  s.cutoff = saved;
  std::size_t count = 0;
  PairTable& tab = s.pairs;
  for (std::size_t k = 0; k < tab.size(); ++k) {
    PairState p = tab.load(k);
    if (p.active) continue;
    const Vec3 dx = s.x[p.i] - s.x[p.j];
    const double d = norm(dx);
    if (d >= reach) continue;
    const Vec3 nc = dx / d;
    p.active = 1;
    p.event = 0;
    p.b1 = -nc;
    p.b2 = nc;
    p.phi = 0.0;
    p.delta_prev = 2.0 * s.material.radius - d;
    p.s = jkr::solve_s(p.delta_prev * s.cp.inv_delta_c, 1.0, s.cp.inv_cbrt6, s.cp.s_break);
    tab.store(k, p);
    s.touched.insert(s.touch_key(p.i, p.j));
    ++count;
  }
  s.forces_valid = false;
  return count;
}

void System::step() { run(1); }

void System::run(std::uint64_t n) {
  Impl& s = *impl_;
  if (s.x.empty()) {
    s.steps += n;
    s.time += static_cast<double>(n) * s.dt;
    return;
  }
  if (n == 0) return;
  if (!s.list_valid) s.rebuild_list();
  if (!s.forces_valid) {
    int ignored = 0;
    s.pair_loop(false, Slice{0, s.tallies.size()}, s.global_state());
    s.reduce_and_kick(false, false, Slice{0, s.x.size()}, s.global_state(), nullptr, ignored, ignored);
    s.process_events(false);
    s.forces_valid = true;
  }
  std::uint64_t done = 0;
  const std::uint64_t base = s.steps;
#ifdef _OPENMP
  if (s.threads > 1) {
    SpinBarrier barrier(1);
    s.domains.resize(static_cast<std::size_t>(s.threads));
#pragma omp parallel num_threads(s.threads)
    {
      // The team may be smaller than asked (nested parallelism, thread limits): the barrier
      // counts the threads there are.
#pragma omp single
      barrier = SpinBarrier(omp_get_num_threads());
      // The domain mode unless relaxation damping is on (its loss is one sum over all
      // monomers each step, which the shared mode keeps in the global arrays).
      const int id = omp_get_thread_num(), count = omp_get_num_threads();
      const std::uint64_t mine =
          count > 1 && s.relax_rate == 0.0 ? s.run_domain(n, id, count, barrier) : s.run_team(n, id, count, barrier);
      if (omp_get_thread_num() == 0) done = mine;
    }
  } else
#endif
  {
    SpinBarrier alone(1);
    done = s.run_team(n, 0, 1, alone);
  }
  s.book_tallies();
  s.ext_valid = false;
  s.steps = base + done;
  s.time = static_cast<double>(s.steps) * s.dt;
  if (s.non_finite) {
    s.non_finite = false;
    s.report_non_finite();
  }
}

double System::time() const { return impl_->time; }
double System::dt() const { return impl_->dt; }
std::uint64_t System::step_count() const { return impl_->steps; }

std::span<const Vec3> System::positions() const {
  if (impl_->order_identity) return impl_->x;
  impl_->refresh_external_views();
  return impl_->ext_x;
}
std::span<const Vec3> System::velocities() const {
  if (impl_->order_identity) return impl_->v;
  impl_->refresh_external_views();
  return impl_->ext_v;
}
std::span<const Vec3> System::angular_velocities() const {
  if (impl_->order_identity) return impl_->w;
  impl_->refresh_external_views();
  return impl_->ext_w;
}

void System::set_velocity(std::size_t i, const Vec3& v) {
  if (i >= impl_->x.size()) throw Error(fmt::format("engine: set_velocity: no particle {}", i));
  if (!is_finite(v)) throw Error(fmt::format("engine: set_velocity: non-finite velocity for particle {}", i));
  impl_->v[impl_->slot[i]] = v;
  if (impl_->ext_valid) impl_->ext_v[i] = v;
}
void System::set_angular_velocity(std::size_t i, const Vec3& omega) {
  if (i >= impl_->x.size()) throw Error(fmt::format("engine: set_angular_velocity: no particle {}", i));
  if (!is_finite(omega)) throw Error(fmt::format("engine: set_angular_velocity: non-finite spin for particle {}", i));
  impl_->w[impl_->slot[i]] = omega;
  if (impl_->ext_valid) impl_->ext_w[i] = omega;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> System::contacts() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const PairTable& tab = impl_->pairs;
  const std::vector<std::uint32_t>& order = impl_->order;
  for (std::size_t k = 0; k < tab.size(); ++k)
    if (tab.active[k]) out.emplace_back(std::minmax(order[tab.i[k]], order[tab.j[k]]));
  std::sort(out.begin(), out.end());
  return out;
}
std::size_t System::contact_count() const {
  std::size_t c = 0;
  for (const std::uint32_t a : impl_->pairs.active) c += a;
  return c;
}
std::uint64_t System::contacts_made() const { return impl_->made; }
std::uint64_t System::contacts_broken() const { return impl_->broken; }
std::uint64_t System::breaks_refused() const { return impl_->refused; }

EnergyBudget System::energy() const {
  const Impl& s = *impl_;
  EnergyBudget e = s.dissipated;
  e.event_energy_pending = s.event_residual;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    e.kinetic_translation += 0.5 * s.mass * norm2(s.v[i]);
    e.kinetic_rotation += 0.5 * s.inertia * norm2(s.w[i]);
  }
  if (s.forces_valid) {
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (!s.pairs.active[k]) continue;
      const PairState p = s.pairs.load(k);
      const PairEnergy pe = pair_energy(s.cp, p, s.x[p.i], s.x[p.j]);
      e.elastic_normal += pe.normal;
      e.elastic_rolling += pe.rolling;
      e.elastic_sliding += pe.sliding;
      e.elastic_twisting += pe.twisting;
    }
  } else {
    // Before the first step the contact radii are not yet solved: solve them here.
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (!s.pairs.active[k]) continue;
      const PairState p = s.pairs.load(k);
      PairState tmp = p;
      const double delta = 2.0 * s.material.radius - norm(s.x[p.i] - s.x[p.j]);
      tmp.s = jkr::solve_s(delta * s.cp.inv_delta_c, p.s, s.cp.inv_cbrt6, s.cp.s_break);
      const PairEnergy pe = pair_energy(s.cp, tmp, s.x[p.i], s.x[p.j]);
      e.elastic_normal += pe.normal;
      e.elastic_rolling += pe.rolling;
      e.elastic_sliding += pe.sliding;
      e.elastic_twisting += pe.twisting;
    }
  }
  return e;
}

Vec3 System::momentum() const {
  const Impl& s = *impl_;
  Vec3 p{};
  for (const Vec3& v : s.v) p += s.mass * v;
  return p;
}

Vec3 System::angular_momentum() const {
  const Impl& s = *impl_;
  Vec3 l{};
  for (std::size_t i = 0; i < s.x.size(); ++i) l += s.mass * cross(s.x[i], s.v[i]) + s.inertia * s.w[i];
  return l;
}

void System::set_relaxation_damping(double rate) {
  if (!std::isfinite(rate) || rate < 0.0) throw Error(fmt::format("engine: relaxation damping rate must be >= 0, got {}", rate));
  impl_->relax_rate = rate;
}

void System::reset_dissipation_counters() {
  EnergyBudget& d = impl_->dissipated;
  d.dissipated_rolling = d.dissipated_sliding = d.dissipated_twisting = 0;
  d.dissipated_breaking = d.dissipated_breaking_extra = d.dissipated_first_contact = 0;
  d.dissipated_damping = d.dissipated_relaxation = 0;
}

const Material& System::material() const { return impl_->material; }
const DerivedConstants& System::constants() const { return impl_->dc; }
const EngineOptions& System::options() const { return impl_->opt; }

}  // namespace sand::physics
