// sand: one program, one subcommand per pipeline stage.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/version.hpp"

namespace {

/// The rule of ARCHITECTURE.md: an error is one line, even when it quotes a user's text.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\0') c = ' ';
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sand: grain-by-grain simulations of dust-aggregate collisions and the collision recipe\n"
               "(Paszun & Dominik 2009). Units are cgs; a value may carry a unit, e.g. 1m/s or 0.6um."};
  app.set_version_flag("--version", std::string("sand ") + sand::kVersion + " (" + sand::kGitRevision + ")\nbuild: " +
                                        sand::build_line());
  app.require_subcommand(1);
  app.fallthrough();
  sand::cli::register_demo(app);
  sand::cli::register_material(app);
  sand::cli::register_validate(app);
  sand::cli::register_models(app);
  sand::cli::register_generate(app);
  sand::cli::register_measure(app);
  sand::cli::register_render(app);
  sand::cli::register_collide(app);
  sand::cli::register_sweep(app);
  sand::cli::register_analyse(app);
  sand::cli::register_growth(app);
  sand::cli::register_recipe(app);
  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would only say "A subcommand is required"
    bool known = false;
    const CLI::App& all = app;
    for (const CLI::App* sub : all.get_subcommands([](const CLI::App*) { return true; }))
      known = known || sub->check_name(argv[1]);
    if (!known) {
      std::fprintf(stderr, "sand: error: unknown command '%s' (see sand --help)\n", one_line(argv[1]).c_str());
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11's own errors (unknown option, missing value, failed check) follow the project's
    // rule too: one line on stderr, exit 1.
    std::fprintf(stderr, "sand: error: %s (see sand --help)\n", one_line(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {  // sand::Error and anything else
    std::fprintf(stderr, "sand: error: %s\n", one_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
