// sand demo: the README's main command. A small default collision, run on built-in defaults,
// with its numbers printed and its pictures written.
#include <cstdio>
#include <memory>

#include "sand/cli/collide_common.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"

namespace sand::cli {

void register_demo(CLI::App& app) {
  struct State {
    CollideOptions o;
    std::size_t n = 200;
    double df = 2.0;
  };
  auto st = std::make_shared<State>();
  st->o.velocity = "2m/s";
  st->o.out_dir = "demo";
  auto* cmd = app.add_subcommand(
      "demo", "run the demo collision: two tunable-PCA aggregates (D_f = 2, k_f = 1.6) head-on, pictures in demo/");
  cmd->add_option("-n", st->n, "monomers per aggregate")->transform(integer_in(1, 100000));
  cmd->add_option("--df", st->df, "fractal dimension of both aggregates")->check(real_in(1.0, 3.0));
  add_collide_options(cmd, st->o, false);
  cmd->callback([st] {
    collision::CollisionSpec spec;
    for (auto* s : {&spec.projectile, &spec.target}) {
      s->generator.method = "tpca";
      s->generator.n = st->n;
      s->generator.df = st->df;
      s->generator.kf = 1.6;
      s->generator.seed = 0;  // derived from --seed
    }
    apply_collide_options(st->o, spec);
    if (!st->o.json)
      std::printf("sand demo: two tpca aggregates (N = %zu each, D_f = %.2f, k_f = 1.6) at %s, b/b_max = %.2f\n",
                st->n, st->df, st->o.velocity.c_str(), st->o.b_frac);
    run_and_report(st->o, spec);
  });
}

}  // namespace sand::cli
