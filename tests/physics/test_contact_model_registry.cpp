// The registry of contact-model presets (contact_model.hpp), row by row: every row's event hooks
// keep momentum and take exactly the energy they book, a refused break reverses the normal
// motion and changes no energy, every row's energies follow the formulas of
// docs/contact-models.md written out here from the material's inputs, its claims (what validate
// expects) equal the analytic values and agree with its energies, and the docs name every row.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sand/core/rng.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/validation.hpp"

using namespace sand;
using namespace sand::physics;

namespace {

// The constants the formulas use, from the material's inputs (cgs), not from derive().
struct Analytic {
  double FcDc;  // F_c delta_c [erg]
  double E_br;  // the seed's scaled break-up energy 2.8e3 gamma^(5/3) R^(4/3) E*^(-2/3) [erg]
  double m0;    // monomer mass [g]
};
Analytic analytic(const Material& m) {
  const double pi = std::numbers::pi, R = 0.5 * m.radius, gamma = m.surface_energy, nu = m.poisson_ratio;
  const double e_star = m.youngs_modulus / (2.0 * (1.0 - nu * nu));
  const double a0 = std::cbrt(9.0 * pi * gamma * R * R / e_star);
  const double delta_c = a0 * a0 / (2.0 * std::cbrt(6.0) * R);
  return {3.0 * pi * gamma * R * delta_c,
          2.8e3 * std::pow(gamma, 5.0 / 3.0) * std::pow(R, 4.0 / 3.0) * std::pow(e_star, -2.0 / 3.0),
          4.0 / 3.0 * pi * m.radius * m.radius * m.radius * m.density};
}
constexpr double kCycle = 0.935503;  // touch-to-break JKR cycle / F_c delta_c (docs: 0.9355)
constexpr double kBreak = 1.542585;  // equilibrium-to-break JKR energy / F_c delta_c (Wada et al. 2007: 1.54)

// What docs/contact-models.md says each preset charges and claims, for the derived E_fc. A new
// row of the registry needs its line here (the test below fails without it).
struct Documented {
  ModelEnergies energies;
  ModelExpectations expected;
};
const std::map<std::string, std::function<Documented(const Analytic&, const BreakCost&)>>& documented() {
  static const std::map<std::string, std::function<Documented(const Analytic&, const BreakCost&)>> m{
      {"jkr", [](const Analytic& a, const BreakCost&) {
         return Documented{{0.0, false, 0.0}, {kCycle * a.FcDc, kBreak * a.FcDc}};
       }},
      {"first-contact", [](const Analytic& a, const BreakCost&) {
         return Documented{{a.E_br - kCycle * a.FcDc, false, 0.0}, {a.E_br, kBreak * a.FcDc}};
       }},
      {"first-contact-every", [](const Analytic& a, const BreakCost&) {
         return Documented{{a.E_br - kCycle * a.FcDc, true, 0.0}, {a.E_br, kBreak * a.FcDc}};
       }},
      {"break-scaled", [](const Analytic& a, const BreakCost&) {
         return Documented{{0.6071 * a.FcDc, false, a.E_br - kBreak * a.FcDc}, {a.E_br, a.E_br}};
       }},
      {"break-cost", [](const Analytic& a, const BreakCost& p) {
         const double extra = p.beta * (a.E_br - kBreak * a.FcDc);
         return Documented{{a.E_br - kCycle * a.FcDc - extra, p.every, extra}, {a.E_br, kBreak * a.FcDc + extra}};
       }},
  };
  return m;
}

TEST(ContactModelRegistry, RowsAreInEnumOrderAndNamed) {
  ASSERT_FALSE(contact_models().empty());
  for (const ContactModelInfo& info : contact_models()) {
    EXPECT_EQ(&contact_model_info(info.model), &info);
    EXPECT_EQ(name(info.model), info.name);
    EXPECT_EQ(parse_contact_model(info.name), info.model);
    EXPECT_FALSE(info.summary.empty()) << info.name;
    EXPECT_FALSE(info.validated.empty()) << info.name;
    EXPECT_TRUE(info.family || info.validated.size() == 1u) << info.name;
    EXPECT_GT(info.sticking_tolerance, 0.0) << info.name;
  }
}

TEST(ContactModelRegistry, EnergiesAndClaimsAreTheDocumentedFormulas) {
  for (const Material& mat : {Material::quartz(), Material::ice()}) {
    const DerivedConstants d = derive(mat);
    const Analytic a = analytic(mat);
    for (const ContactModelInfo& info : contact_models()) {
      const auto it = documented().find(std::string(info.name));
      if (it == documented().end()) {
        ADD_FAILURE() << "preset " << info.name << ": no documented formula in this test (docs/contact-models.md)";
        continue;
      }
      for (const BreakCost& p : info.validated) {
        const std::string at = mat.name + " " + describe(info.model, p);
        const Documented want = it->second(a, p);
        const ModelEnergies e = model_energies(info.model, d, p);
        const ModelExpectations x = model_expectations(info.model, d, p);
        // The coefficients are rounded to 5-6 digits, and F_c delta_c is 1/117 of E_br.
        EXPECT_NEAR(e.first_contact, want.energies.first_contact, 1e-4 * a.FcDc) << at;
        EXPECT_NEAR(e.break_extra, want.energies.break_extra, 1e-4 * a.FcDc) << at;
        EXPECT_EQ(e.every_contact, want.energies.every_contact) << at;
        EXPECT_NEAR(x.sticking_energy, want.expected.sticking_energy, 1e-4 * a.FcDc) << at;
        EXPECT_NEAR(x.separation_energy, want.expected.separation_energy, 1e-4 * a.FcDc) << at;
        // validate's expected sticking velocity is the analytic one, 1/2 (m0/2) v^2 = E.
        const double v = std::sqrt(4.0 * expected_sticking_energy(d, info.model, p) / d.mass);
        EXPECT_NEAR(v, std::sqrt(4.0 * want.expected.sticking_energy / a.m0), 1e-5 * v) << at;
        EXPECT_EQ(expected_separation_energy(d, info.model, p), x.separation_energy) << at;
      }
    }
  }
  // The figures of docs/contact-models.md (quartz): 0.1326 m/s without extra loss, 1.478 m/s
  // with any of them.
  const DerivedConstants q = derive(Material::quartz());
  EXPECT_NEAR(std::sqrt(4.0 * expected_sticking_energy(q, ContactModel::jkr) / q.mass), 13.255, 0.001);
  EXPECT_NEAR(std::sqrt(4.0 * expected_sticking_energy(q, ContactModel::break_scaled) / q.mass), 147.81, 0.01);
}

// The claims are what the energies add up to, for any material, also one whose own E_fc is below
// or above what the break alone costs: a pair sticks below the JKR cycle plus every loss on its
// way to a bounce, and a pair at rest separates with the JKR break plus the break extra.
TEST(ContactModelRegistry, ClaimsAgreeWithTheEnergies) {
  std::vector<Material> materials{Material::quartz(), Material::ice()};
  for (const double share : {0.0, 0.1, 2.0}) {
    Material m = Material::quartz();
    const DerivedConstants d = derive(m);
    m.first_contact_energy = share * d.E_br;
    materials.push_back(m);
  }
  for (const Material& mat : materials) {
    const DerivedConstants d = derive(mat);
    for (const ContactModelInfo& info : contact_models()) {
      for (const BreakCost& p : info.validated) {
        const std::string at = fmt::format("{} E_fc {:g}: {}", mat.name, d.first_contact_energy, describe(info.model, p));
        const ModelEnergies e = model_energies(info.model, d, p);
        const ModelExpectations x = model_expectations(info.model, d, p);
        EXPECT_GE(e.first_contact, 0.0) << at;
        EXPECT_GE(e.break_extra, 0.0) << at;
        EXPECT_NEAR(x.sticking_energy, d.E_cycle_jkr + e.first_contact + e.break_extra, 1e-12 * d.E_br) << at;
        EXPECT_NEAR(x.separation_energy, d.E_break_jkr + e.break_extra, 1e-12 * d.E_br) << at;
      }
    }
  }
}

double kinetic(double m, const Vec3& a, const Vec3& b) { return 0.5 * m * (norm2(a) + norm2(b)); }

// Random pairs, approaching and separating, from far below to far above every threshold, through
// both hooks of every row: momentum kept to the bit, the impulse along n_c, the kinetic energy
// lowered by exactly what is booked (and by no more than the preset's energy), a refused break
// reversing the normal motion at no energy change.
TEST(ContactModelRegistry, HooksKeepMomentumAndBookWhatTheyTake) {
  const DerivedConstants d = derive(Material::quartz());
  const double m = d.mass;
  Rng rng(27);
  for (const ContactModelInfo& info : contact_models()) {
    for (const BreakCost& p : info.validated) {
      const std::string at = describe(info.model, p);
      const ModelEnergies e = model_energies(info.model, d, p);
      int charged = 0, refused = 0;
      for (int k = 0; k < 400; ++k) {
        const Vec3 nc = rng.unit_vector();
        // Relative normal energy 1/4 m u^2 from 1e-3 to 1e3 E_br, either sign, plus a tangential part.
        const double energy = d.E_br * std::pow(10.0, rng.uniform(-3.0, 3.0));
        const double u = (k % 2 ? 1.0 : -1.0) * std::sqrt(4.0 * energy / m);
        const Vec3 t = cross(nc, rng.unit_vector());
        const Vec3 common = u * rng.unit_vector();
        const Vec3 v1 = common + 0.5 * u * nc + 0.3 * u * t, v2 = common - 0.5 * u * nc;
        const double u0 = dot(v1 - v2, nc);
        const Vec3 tangential0 = (v1 - v2) - u0 * nc;
        for (const int hook : {0, 1, 2}) {  // formed (first), formed (again), broken
          const EventOutcome r = hook < 2 ? on_contact_formed(e, v1, v2, nc, m, hook == 0)
                                          : on_contact_broken(e, v1, v2, nc, m);
          const std::string where = fmt::format("{} hook {} u {:g}", at, hook, u0);
          if (r.kind == EventOutcome::Kind::none) {
            EXPECT_EQ(r.dissipated, 0.0) << where;
            EXPECT_EQ(norm(r.dv1) + norm(r.dv2), 0.0) << where;
            continue;
          }
          // Momentum: equal and opposite, along the line of centres (no torque about the pair).
          EXPECT_EQ(r.dv1.x + r.dv2.x, 0.0) << where;
          EXPECT_EQ(r.dv1.y + r.dv2.y, 0.0) << where;
          EXPECT_EQ(r.dv1.z + r.dv2.z, 0.0) << where;
          EXPECT_LE(norm(cross(nc, r.dv1)), 1e-14 * norm(r.dv1) + 1e-300) << where;
          const Vec3 a = v1 + r.dv1, b = v2 + r.dv2;
          const double ke0 = kinetic(m, v1, v2), ke1 = kinetic(m, a, b);
          const Vec3 tangential1 = (a - b) - dot(a - b, nc) * nc;
          EXPECT_LE(norm(tangential1 - tangential0), 1e-12 * std::abs(u0)) << where;
          if (r.kind == EventOutcome::Kind::refused) {
            ++refused;
            ASSERT_EQ(hook, 2) << where;  // only a break is refused
            EXPECT_EQ(r.dissipated, 0.0) << where;
            EXPECT_NEAR(ke1, ke0, 1e-12 * ke0) << where;
            EXPECT_NEAR(dot(a - b, nc), u0 > 0.0 ? -u0 : u0, 1e-12 * std::abs(u0)) << where;
            EXPECT_TRUE(u0 <= 0.0 || 0.25 * m * u0 * u0 < e.break_extra) << where;  // it could not pay
            continue;
          }
          ++charged;
          EXPECT_NEAR(ke0 - ke1, r.dissipated, 1e-9 * ke0) << where;
          EXPECT_GE(r.dissipated, 0.0) << where;
          if (hook < 2) {
            EXPECT_TRUE(hook == 0 || e.every_contact) << where;
            // (k - (k - E) rounds at the scale of the pair's energy k.)
            EXPECT_LE(r.dissipated, e.first_contact + 1e-12 * ke0) << where;
            if (u0 < 0.0) {
              // An approaching pair loses min(E_fc, its normal energy) and does not turn round.
              EXPECT_NEAR(r.dissipated, std::min(e.first_contact, 0.25 * m * u0 * u0), 1e-9 * ke0) << where;
              EXPECT_LE(dot(a - b, nc), 1e-12 * std::abs(u0)) << where;
            } else {
              EXPECT_EQ(r.dissipated, 0.0) << where;  // a separating pair is left alone
            }
          } else {
            EXPECT_NEAR(r.dissipated, e.break_extra, 1e-12 * ke0) << where;
            EXPECT_GE(dot(a - b, nc), 0.0) << where;  // still separating
          }
        }
      }
      // Each rule was exercised: a preset with a break extra both charged and refused breaks.
      if (e.break_extra > 0.0) {
        EXPECT_GT(refused, 0) << at;
      }
      if (e.first_contact > 0.0 || e.break_extra > 0.0) {
        EXPECT_GT(charged, 0) << at;
      }
    }
  }
}

// A refused break, against the numbers: a pair separating at 1/4 m u^2 = E_extra / 2 comes back
// at -u with the tangential motion and both monomers' common motion untouched.
TEST(ContactModelRegistry, RefusedBreakReversesTheNormalMotion) {
  const DerivedConstants d = derive(Material::quartz());
  const ModelEnergies e = model_energies(ContactModel::break_scaled, d);
  const Vec3 nc = normalized(Vec3{1, -2, 0.5});
  const double u = std::sqrt(4.0 * 0.5 * e.break_extra / d.mass);
  const Vec3 v1 = 0.5 * u * nc + Vec3{3, 1, 0}, v2 = -0.5 * u * nc + Vec3{3, 1, 0};
  const EventOutcome r = on_contact_broken(e, v1, v2, nc, d.mass);
  ASSERT_EQ(r.kind, EventOutcome::Kind::refused);
  EXPECT_NEAR(dot(v1 + r.dv1 - v2 - r.dv2, nc), -u, 1e-12 * u);
  EXPECT_LT(norm(v1 + r.dv1 + v2 + r.dv2 - (v1 + v2)), 1e-12 * u);
  EXPECT_NEAR(kinetic(d.mass, v1 + r.dv1, v2 + r.dv2), kinetic(d.mass, v1, v2), 1e-12 * kinetic(d.mass, v1, v2));
  // With twice the cost it pays and leaves with 1/4 m u'^2 = E_extra.
  const double w = std::sqrt(4.0 * 2.0 * e.break_extra / d.mass);
  const EventOutcome paid = on_contact_broken(e, 0.5 * w * nc, -0.5 * w * nc, nc, d.mass);
  ASSERT_EQ(paid.kind, EventOutcome::Kind::charged);
  const double w1 = dot((0.5 * w * nc + paid.dv1) - (-0.5 * w * nc + paid.dv2), nc);
  EXPECT_NEAR(0.25 * d.mass * w1 * w1, e.break_extra, 1e-9 * e.break_extra);
  // The presets without a break extra do nothing at a break.
  EXPECT_EQ(on_contact_broken(model_energies(ContactModel::jkr, d), v1, v2, nc, d.mass).kind, EventOutcome::Kind::none);
}

TEST(ContactModelRegistry, RecordAndCommandLineComeFromTheRow) {
  const DerivedConstants d = derive(Material::quartz());
  for (const ContactModelInfo& info : contact_models()) {
    for (const BreakCost& p : info.validated) {
      const nlohmann::json j = model_json(info.model, p, d);
      const ModelEnergies e = model_energies(info.model, d, p);
      EXPECT_EQ(j.at("name"), info.name);
      EXPECT_EQ(j.at("description"), describe(info.model, p));
      EXPECT_EQ(j.at("first_contact_energy").get<double>(), e.first_contact);
      EXPECT_EQ(j.at("break_extra_energy").get<double>(), e.break_extra);
      EXPECT_EQ(j.at("every_contact").get<bool>(), e.every_contact);
      EXPECT_EQ(j.contains("break_cost"), info.family);
      EXPECT_EQ(command_line(info.model, p).rfind(fmt::format("--model {}", info.name), 0), 0u);
    }
  }
  EXPECT_EQ(command_line(ContactModel::break_cost, {0.3, false}), "--model break-cost --break-cost 0.3 --first-contact once");
  EXPECT_EQ(command_line(ContactModel::jkr, {}), "--model jkr");
}

// docs/contact-models.md names every row in its table of presets and has a measured row for every
// point `sand validate models` checks.
TEST(ContactModelRegistry, DocsNameEveryPreset) {
  std::ifstream f(SAND_SOURCE_DIR "/docs/contact-models.md");
  ASSERT_TRUE(f) << "docs/contact-models.md";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  for (const ContactModelInfo& info : contact_models()) {
    EXPECT_NE(doc.find(fmt::format("| `{}`", info.name)), std::string::npos)
        << "docs/contact-models.md: no row for preset " << info.name << " in the table of presets";
    for (const BreakCost& p : info.validated)
      EXPECT_NE(doc.find(fmt::format("| {} |", describe(info.model, p))), std::string::npos)
          << "docs/contact-models.md: no measured row for " << describe(info.model, p);
  }
}

}  // namespace
