#pragma once
// The lane-by-lane check of the batched kernel (pair_batch.hpp) against the scalar reference
// (contact_law.hpp), shared by test_kernels.cpp (as built) and test_pair_batch_bitwise.cpp
// (compiled without FMA contraction, to the bit). Internal linkage throughout.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sand/core/material.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/core/rng.hpp"
#include "sand/physics/contact_law.hpp"
#include "sand/physics/pair_batch.hpp"
#include "sand/physics/pair_table.hpp"

namespace batch_test {
namespace {

using namespace sand;
using namespace sand::physics;

/// Contact parameters of quartz with every channel elastic.
ContactParams quartz_params(bool inelastic) {
  const Material m = Material::quartz();
  const DerivedConstants d = derive(m);
  return contact_params(m, d, d.k_r, d.k_s, d.k_t, 0.0, 1e-10, inelastic, true);
}

// Rolling: both pointers tilted about random axes (past the rolling and the sliding limit);
// PureRoll: the two monomers turned the opposite ways about one axis normal to the line of
// centres, as two gears roll (past the rolling limit only: Delta n stays along n_c).
enum class Lane { Regular, Fast, Apart, Forming, Breaking, Rolling, PureRoll, Spinning };

/// A table of pairs (2k, 2k + 1) of the given kinds, with positions and half-step spins.
struct Batch {
  PairTable table;
  std::vector<Vec3> x, w;
  std::vector<Lane> kind;
};

Batch make_batch(const ContactParams& p, const std::vector<Lane>& kinds, Rng& rng) {
  Batch b;
  b.kind = kinds;
  b.table.resize(kinds.size());
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const Lane kind = kinds[k];
    const Vec3 u = rng.unit_vector();
    double delta = rng.uniform(-0.8, 2.5) * p.delta_c;  // overlap now [cm]
    if (kind == Lane::Apart) delta = -0.05 * p.r;
    if (kind == Lane::Forming) delta = 0.1 * p.delta_c;
    if (kind == Lane::Breaking) delta = -1.01 * p.delta_c;
    const Vec3 x1 = rng.uniform(-1e-3, 1e-3) * rng.unit_vector();
    const Vec3 x2 = x1 - (2.0 * p.r - delta) * u;  // n_c = (x1 - x2)/d = u
    b.x.push_back(x1);
    b.x.push_back(x2);
    // A spinning lane turns one of its monomers (alternately the first and the second) fast.
    const double slow = 1e-5 / p.dt, fast = 0.02 / p.dt;
    const bool spin = kind == Lane::Spinning;
    b.w.push_back((spin && k % 2 == 0 ? fast : slow) * rng.unit_vector());
    b.w.push_back((spin && k % 2 == 1 ? fast : slow) * rng.unit_vector());
    PairState st{static_cast<std::uint32_t>(2 * k), static_cast<std::uint32_t>(2 * k + 1), 0, 0, p.s_touch,
                 0, 0, 0, 0, {}, {}};
    if (kind != Lane::Apart && kind != Lane::Forming) {
      // In contact: the warm start is the root at a slightly different overlap (last step),
      // the pointers are a little turned, the twist below its limit.
      // A fast lane's root moved farther since the last step: its solve takes a third
      // Halley iteration.
      const double last = delta - (kind == Lane::Fast ? 0.05 : 0.003) * p.delta_c;
      st.active = 1;
      st.s = jkr::solve_s(last * p.inv_delta_c, 1.0, p.inv_cbrt6, p.s_break);
      const double tilt = kind == Lane::Rolling ? 0.05 : 3e-4;
      st.b1 = rotate(from_axis_angle(rng.unit_vector(), tilt), -u);
      st.b2 = rotate(from_axis_angle(rng.unit_vector(), tilt), u);
      if (kind == Lane::PureRoll) {
        const Vec3 axis = normalized(cross(u, rng.unit_vector()));
        st.b1 = rotate(from_axis_angle(axis, 0.02), -u);
        st.b2 = rotate(from_axis_angle(axis, -0.02), u);
      }
      st.phi = rng.uniform(-0.5, 0.5) * p.phi_crit;
      st.energy = 1e-10;
    }
    b.table.store(k, st);
    b.table.store_force(k, PairForce{{1e-3, 2e-3, 3e-3}, {1e-7, 0, 0}, {0, 1e-7, 0}});
  }
  return b;
}

/// a and b agree to `tol` of the quantity's natural scale (or of b, when b is larger); tol = 0:
/// the same number.
void expect_close(double a, double b, double scale, double tol, const char* what, std::size_t k) {
  if (tol == 0.0) {
    EXPECT_EQ(a, b) << what << " of pair " << k << " (differs by " << a - b << ")";
  } else {
    EXPECT_NEAR(a, b, tol * std::max(scale, std::abs(b))) << what << " of pair " << k;
  }
}

/// The batch against evaluate_pair lane by lane on a table of regular and special lanes; the
/// results agree to `tol` (expect_close), every event, slip and fast spin is handed back.
void check_pair_batch(double tol) {
  using batch::kWidth;
  for (const bool inelastic : {true, false}) {
    const ContactParams p = quartz_params(inelastic);
    Rng rng(11);
    std::vector<Lane> kinds;
    const Lane special[] = {Lane::Apart,    Lane::Forming,  Lane::Breaking, Lane::Rolling,
                            Lane::PureRoll, Lane::Spinning, Lane::Fast};
    for (std::size_t k = 0; k < 8 * kWidth; ++k) kinds.push_back(k % 3 == 2 ? special[(k / 3) % 7] : Lane::Regular);
    const Batch original = make_batch(p, kinds, rng);
    Batch fast = original;
    std::size_t handed_back = 0, regular = 0, rolled = 0;
    for (std::size_t k0 = 0; k0 < kinds.size(); k0 += kWidth) {
      batch::RollSlips slips;
      const unsigned rest = batch::evaluate(p, fast.table, k0, fast.x.data(), fast.w.data(), slips);
      for (std::size_t l = 0; l < kWidth; ++l) {
        const std::size_t k = k0 + l;
        const Lane kind = kinds[k];
        const bool back = (rest >> l) & 1u;
        handed_back += back;
        // Every lane with an event, a sliding slip or a large turn goes back; with every channel
        // elastic a tilt is no slip. Lanes with nothing to do, regular lanes and pure rolling
        // slips stay (a rolling slip is booked in `slips`).
        const bool must_go_back = kind == Lane::Forming || kind == Lane::Breaking || kind == Lane::Spinning ||
                                  (kind == Lane::Rolling && inelastic);
        EXPECT_EQ(back, must_go_back) << "pair " << k << " kind " << static_cast<int>(kind);
        const bool slipped = (slips.lanes >> l) & 1u;
        EXPECT_EQ(slipped, kind == Lane::PureRoll && inelastic) << "pair " << k;
        rolled += slipped;
        const PairState before = original.table.load(k);
        const PairState after = fast.table.load(k);
        if (back || kind == Lane::Apart) {
          // Untouched: the scalar path starts from the same state.
          EXPECT_EQ(after.s, before.s);
          EXPECT_EQ(after.b1, before.b1);
          EXPECT_EQ(after.phi, before.phi);
          EXPECT_EQ(fast.table.load_force(k).f, original.table.load_force(k).f);
          continue;
        }
        ++regular;
        PairState ref = before;
        PairForce ref_f = original.table.load_force(k);
        PairTally tally;
        const Vec3 &x1 = original.x[ref.i], &x2 = original.x[ref.j];
        evaluate_pair(p, ref, x1, x2, {}, {}, original.w[ref.i], original.w[ref.j], 2.4e-12, 3.5e-21, true, ref_f,
                      tally);
        EXPECT_EQ(tally.events(), 0u);
        EXPECT_EQ(tally.sliding, 0.0);
        EXPECT_EQ(tally.twisting, 0.0);
        if (slipped) {
          EXPECT_GT(tally.rolling, 0.0);
          expect_close(slips.energy[l], tally.rolling, p.F_c * p.delta_c, tol, "rolling loss", k);
        } else {
          EXPECT_EQ(tally.rolling, 0.0);
        }
        const PairForce got = fast.table.load_force(k);
        const double fs = p.F_c, ts = p.F_c * p.r, es = p.F_c * p.delta_c;
        expect_close(after.s, ref.s, 1.0, tol, "s", k);
        expect_close(after.phi, ref.phi, p.phi_crit, tol, "phi", k);
        expect_close(after.energy, ref.energy, es, tol, "energy", k);
        expect_close(after.delta_prev, ref.delta_prev, p.delta_c, tol, "delta", k);
        for (int c = 0; c < 3; ++c) {
          expect_close(after.b1[c], ref.b1[c], 1.0, tol, "b1", k);
          expect_close(after.b2[c], ref.b2[c], 1.0, tol, "b2", k);
          expect_close(got.f[c], ref_f.f[c], fs, tol, "force", k);
          expect_close(got.t1[c], ref_f.t1[c], ts, tol, "torque 1", k);
          expect_close(got.t2[c], ref_f.t2[c], ts, tol, "torque 2", k);
        }
      }
    }
    EXPECT_GT(regular, kinds.size() / 2);  // the batch did most of the work
    EXPECT_GT(handed_back, 0u);
    EXPECT_EQ(rolled > 0, inelastic);
  }
}

}  // namespace
}  // namespace batch_test
