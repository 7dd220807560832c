#include "sand/render/measured_scene.hpp"

#include <string>

#include <fmt/format.h>

namespace sand::render {

void add_measures(Scene& scene, nlohmann::json& entry, const aggregate::Structure& st, bool circles, bool annotate) {
  scene.options.r_out = st.r_out;
  scene.options.r_sigma = st.r_sigma;
  scene.options.draw_r_out = circles;
  scene.options.draw_r_sigma = circles;
  if (annotate) {
    const std::string phi = fmt::format("\\phi_\\sigma = {:.3f}", st.phi_sigma);
    std::string& caption = scene.options.caption;
    caption = caption.empty() ? phi : caption + ", " + phi;
  }
  entry["r_out"] = st.r_out;
  entry["r_sigma"] = st.r_sigma;
  entry["phi_sigma"] = st.phi_sigma;
  entry["area_method"] = st.area_method;
}

}  // namespace sand::render
