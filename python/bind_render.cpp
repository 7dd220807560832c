// sand._sand, pictures: render (the scenes of `sand render`, src/sand/cli/cmd_render.cpp, from
// aggregates in memory), one picture or panels.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/render/measured_scene.hpp"
#include "sand/render/render.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

using Vec = std::array<double, 3>;

sand::Vec3 vec(const Vec& v) { return {v[0], v[1], v[2]}; }

// aggregates: (positions, radius, file-or-None) each; views: one for all or one per aggregate;
// labels: None or an int array per aggregate (one per monomer). The JSON of `sand render --json`.
py::dict render_py(const std::vector<py::tuple>& aggregates, const std::string& output, int size, int height,
                   const std::vector<Vec>& views, const Vec& up, bool circles, bool annotate,
                   const std::vector<std::string>& captions, const std::string& title, const std::string& colour_by,
                   const std::vector<std::optional<std::vector<int>>>& labels, bool scale_bar, double scale_bar_um,
                   bool transparent, int columns, bool common_scale, std::size_t orientations,
                   const std::string& area, std::uint64_t seed) {
  if (aggregates.empty()) throw sand::Error("aggregates: give at least one aggregate");
  if (output.empty()) throw sand::Error("output: give the PNG file to write");
  if (captions.size() > aggregates.size())
    throw sand::Error(fmt::format("captions: {} captions for {} aggregates", captions.size(), aggregates.size()));
  if (colour_by != "none" && colour_by != "components")
    throw sand::Error(fmt::format("colour_by: expected 'none' or 'components', got '{}'", colour_by));
  if (!labels.empty() && labels.size() != aggregates.size())
    throw sand::Error(fmt::format("labels: {} label arrays for {} aggregates", labels.size(), aggregates.size()));
  if (views.size() > 1 && views.size() != aggregates.size())
    throw sand::Error(fmt::format("view: give one direction or one per aggregate, got {} for {}", views.size(),
                                  aggregates.size()));
  if (size < 16 || size > 16384) throw sand::Error(fmt::format("size must be in 16..16384 px, got {}", size));
  if (height != 0 && (height < 16 || height > 16384))
    throw sand::Error(fmt::format("height must be in 16..16384 px, got {}", height));
  if (columns < 0) throw sand::Error(fmt::format("columns must be >= 0, got {}", columns));
  if (!(scale_bar_um >= 0)) throw sand::Error(fmt::format("scale_bar_um must be >= 0, got {}", scale_bar_um));
  const bool need_measure = circles || annotate;

  sand::render::RenderOptions base;
  base.width_px = size;
  base.height_px = height > 0 ? height : size;
  base.view_dir = views.empty() ? sand::Vec3{0, 0, -1} : vec(views.front());
  base.up = vec(up);
  base.transparent = transparent;
  base.scale_bar = scale_bar;
  base.scale_bar_um = scale_bar_um;
  sand::aggregate::MeasureOptions mopt;
  mopt.orientations = orientations;
  mopt.area_method = area;
  mopt.seed = seed;

  std::vector<sand::render::Scene> scenes;
  json inputs = json::array();
  for (std::size_t i = 0; i < aggregates.size(); ++i) {
    const py::tuple& t = aggregates[i];
    if (t.size() != 3) throw sand::Error("aggregates: expected (positions, radius, file) for each");
    const std::string what = fmt::format("aggregates[{}]", i);
    const sand::aggregate::Aggregate agg = sand_py::aggregate_of(t[0], t[1].cast<double>(), py::none(), what);
    sand::render::Scene s;
    s.centres = agg.positions;
    s.radius = agg.monomer_radius;
    s.options = base;
    if (views.size() > 1) s.options.view_dir = vec(views[i]);
    if (!labels.empty() && labels[i]) {
      if (labels[i]->size() != agg.size())
        throw sand::Error(fmt::format("labels[{}]: {} labels for {} monomers", i, labels[i]->size(), agg.size()));
      s.labels = *labels[i];
    } else if (colour_by == "components") {
      s.labels = sand::aggregate::touching_components(agg);
    }
    const sand::Vec3& vd = s.options.view_dir;
    json entry{{"n", agg.size()}, {"monomer_radius", agg.monomer_radius}, {"view", {vd.x, vd.y, vd.z}}};
    if (t[2].is_none()) entry["in_memory"] = true;
    else entry["file"] = t[2].cast<std::string>();
    s.options.caption = i < captions.size() ? captions[i] : std::string();
    if (need_measure) {
      sand::aggregate::Structure st;
      {
        py::gil_scoped_release release;
        st = sand::aggregate::measure(agg, mopt);
      }
      sand::render::add_measures(s, entry, st, circles, annotate);
    }
    inputs.push_back(entry);
    scenes.push_back(std::move(s));
  }
  {
    py::gil_scoped_release release;
    if (scenes.size() == 1 && title.empty()) {
      const sand::render::Scene& s = scenes.front();
      sand::render::render_png(s.centres, s.radius, s.labels, s.options, output);
    } else {
      sand::render::PanelLayout layout;
      layout.columns = columns;
      layout.panel_width_px = base.width_px;
      layout.panel_height_px = base.height_px;
      layout.common_scale = common_scale;
      layout.title = title;
      layout.transparent = transparent;
      sand::render::render_panels(scenes, layout, output);
    }
  }
  const json out{{"program", sand::program_info()},
                 {"output", output},
                 {"inputs", inputs},
                 {"size_px", {base.width_px, base.height_px}},
                 {"measure", {{"orientations", orientations}, {"area_method", area}, {"seed", seed}}},
                 {"units", "cm"}};
  return sand_py::to_py(out).cast<py::dict>();
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("render", &render_py, py::arg("aggregates"), py::arg("output"), py::arg("size"), py::arg("height"),
        py::arg("views"), py::arg("up"), py::arg("circles"), py::arg("annotate"), py::arg("captions"), py::arg("title"),
        py::arg("colour_by"), py::arg("labels"), py::arg("scale_bar"), py::arg("scale_bar_um"), py::arg("transparent"),
        py::arg("columns"), py::arg("common_scale"), py::arg("orientations"), py::arg("area"), py::arg("seed"),
        "draw aggregates into a PNG (several: panels), as `sand render`; what was drawn as `sand render --json`");
}
