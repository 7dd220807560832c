// sand render FILE.xyz [FILE2.xyz ...] -o FILE.png: pictures of aggregates as shaded spheres,
// optionally with the R_out (black) and R_sigma (grey) circles and the phi_sigma annotation.
// Several files make one multi-panel picture (like the seed's Fig. "sample").
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/render/measured_scene.hpp"
#include "sand/render/render.hpp"

namespace sand::cli {

namespace {

struct RenderArgs {
  std::vector<std::string> inputs;
  std::string output;
  int size = 800;
  int height = 0;
  std::vector<std::string> views;  // one for all files, or one per file; default 0,0,-1
  std::string up = "0,1,0";
  bool circles = false;
  bool annotate = false;
  std::vector<std::string> captions;
  std::string title;
  std::string colour_by = "none";
  bool no_scale_bar = false;
  double scale_bar_um = 0;
  bool transparent = false;
  int columns = 0;
  bool common_scale = false;
  std::size_t orientations = 256;
  std::string area_method = "exact";
  std::uint64_t seed = 1;
  bool json = false;
};

Vec3 parse_vec(const std::string& text, const char* what) {
  std::istringstream in(text);
  double v[3];
  char sep = 0;
  bool ok = static_cast<bool>(in >> v[0]);
  for (int k = 1; ok && k < 3; ++k) ok = (in >> sep) && sep == ',' && (in >> v[k]);
  std::string rest;
  if (!ok || (in >> rest)) throw Error(fmt::format("{}: expected x,y,z, got '{}'", what, text));
  return {v[0], v[1], v[2]};
}

void run_render(const RenderArgs& a) {
  if (a.inputs.empty()) throw Error("render: give at least one aggregate file");
  if (a.captions.size() > a.inputs.size()) {
    throw Error(fmt::format("--caption: {} captions for {} files", a.captions.size(), a.inputs.size()));
  }
  if (a.colour_by != "none" && a.colour_by != "components") {
    throw Error(fmt::format("--colour-by: expected none or components, got '{}'", a.colour_by));
  }
  if (a.views.size() > 1 && a.views.size() != a.inputs.size()) {
    throw Error(fmt::format("--view: give one direction or one per file, got {} for {} files", a.views.size(),
                            a.inputs.size()));
  }
  if (a.size < 16 || a.size > 16384) throw Error(fmt::format("--size must be in 16..16384 px, got {}", a.size));
  if (a.height != 0 && (a.height < 16 || a.height > 16384)) {
    throw Error(fmt::format("--height must be in 16..16384 px, got {}", a.height));
  }
  std::vector<Vec3> views;
  for (const std::string& v : a.views) views.push_back(parse_vec(v, "--view"));
  if (views.empty()) views.push_back({0, 0, -1});
  const bool need_measure = a.circles || a.annotate || a.json;

  render::RenderOptions base;
  base.width_px = a.size;
  base.height_px = a.height > 0 ? a.height : a.size;
  base.view_dir = views.front();
  base.up = parse_vec(a.up, "--up");
  base.transparent = a.transparent;
  base.scale_bar = !a.no_scale_bar;
  base.scale_bar_um = a.scale_bar_um;

  aggregate::MeasureOptions mopt;
  mopt.orientations = a.orientations;
  mopt.area_method = a.area_method;
  mopt.seed = a.seed;

  std::vector<render::Scene> scenes;
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    const aggregate::Aggregate agg = aggregate::read_xyz(a.inputs[i]);
    render::Scene s;
    s.centres = agg.positions;
    s.radius = agg.monomer_radius;
    s.options = base;
    s.options.view_dir = views[views.size() == 1 ? 0 : i];
    if (a.colour_by == "components") s.labels = aggregate::touching_components(agg);
    const Vec3& vd = s.options.view_dir;
    nlohmann::json entry{
        {"file", a.inputs[i]}, {"n", agg.size()}, {"monomer_radius", agg.monomer_radius}, {"view", {vd.x, vd.y, vd.z}}};
    s.options.caption = i < a.captions.size() ? a.captions[i] : std::string();
    if (need_measure) render::add_measures(s, entry, aggregate::measure(agg, mopt), a.circles, a.annotate);
    files.push_back(entry);
    scenes.push_back(std::move(s));
  }

  if (scenes.size() == 1 && a.title.empty()) {
    const render::Scene& s = scenes.front();
    render::render_png(s.centres, s.radius, s.labels, s.options, a.output);
  } else {
    render::PanelLayout layout;
    layout.columns = a.columns;
    layout.panel_width_px = base.width_px;
    layout.panel_height_px = base.height_px;
    layout.common_scale = a.common_scale;
    layout.title = a.title;
    layout.transparent = a.transparent;
    render::render_panels(scenes, layout, a.output);
  }

  if (a.json) {
    nlohmann::json out{
        {"program", program_info()},
        {"output", a.output},
        {"inputs", files},
        {"size_px", {base.width_px, base.height_px}},
        {"measure", {{"orientations", a.orientations}, {"area_method", a.area_method}, {"seed", a.seed}}},
        {"units", "cm"}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("wrote %s (%zu aggregate%s)\n", a.output.c_str(), scenes.size(), scenes.size() == 1 ? "" : "s");
  }
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "draw aggregates as shaded spheres into a PNG (several files: panels)");
  cmd->add_option("FILE", args->inputs, "aggregate file(s), extended XYZ")->required();
  cmd->add_option("-o,--output", args->output, "PNG to write")->required();
  cmd->add_option("--size", args->size, "picture (panel) width in px; also the height unless --height")
      ->capture_default_str()
      ->transform(integer_in(16, 16384));
  cmd->add_option("--height", args->height, "picture (panel) height in px (default: --size)")
      ->transform(integer_in(0, 16384));
  cmd->add_option("--view", args->views,
                  "direction the viewer looks along, x,y,z (default 0,0,-1); repeat for one per file")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--up", args->up, "screen-up direction, x,y,z")->capture_default_str();
  cmd->add_flag("--circles", args->circles, "draw the R_out (black) and R_sigma (grey) circles");
  cmd->add_flag("--annotate", args->annotate, "add the measured phi_sigma to the caption");
  cmd->add_option("--caption", args->captions,
                  "caption (repeat for one per file); markup: _{sub} ^{sup} \\phi \\sigma ...")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--title", args->title, "title above the panels");
  cmd->add_option("--colour-by,--color-by", args->colour_by, "none | components (touching fragments)")
      ->capture_default_str();
  cmd->add_flag("--no-scale-bar", args->no_scale_bar, "omit the scale bar");
  cmd->add_option("--scale-bar-um", args->scale_bar_um, "scale bar length in um (default: automatic)")
      ->check(real_in(0.0, 1e9));
  cmd->add_flag("--transparent", args->transparent, "transparent background");
  cmd->add_option("--columns", args->columns, "panels per row (default: all in one row)")->transform(integer_in(0, 1000));
  cmd->add_flag("--common-scale", args->common_scale, "draw all panels at the same scale");
  cmd->add_option("--orientations", args->orientations, "directions for R_sigma (sand measure)")
      ->capture_default_str()
      ->transform(integer_in(1, 100000));
  cmd->add_option("--area-method", args->area_method, "exact | pixel (sand measure)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the orientation set for R_sigma")
      ->capture_default_str()
      ->transform(seed_value());
  cmd->add_flag("--json", args->json, "print what was drawn (and the measures) as JSON");
  cmd->callback([args] { run_render(*args); });
}

}  // namespace sand::cli
