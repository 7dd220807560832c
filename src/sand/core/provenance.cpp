#include "sand/core/provenance.hpp"

#include "sand/core/build_info.hpp"
#include "sand/core/version.hpp"

namespace sand {

nlohmann::json program_info() {
  return {{"program", "sand"}, {"version", kVersion}, {"git", kGitRevision}, {"build", build_info()}};
}

nlohmann::json build_info() {
  return {{"compiler", kBuildCompiler},
          {"type", kBuildType},
          {"march", kBuildMarch},
          {"native", kBuildNative},
          {"cxx_flags", kBuildCxxFlags}};
}

std::string build_line() {
  std::string line = std::string(kBuildCompiler) + ", " + kBuildType + ", -march " + kBuildMarch;
  if (*kBuildCxxFlags != '\0') line += ", CXXFLAGS " + std::string(kBuildCxxFlags);
  return line;
}

namespace {

void put(nlohmann::json& j, const DerivedField& f, const DerivedConstants& d) {
  j[std::string(f.name)] = d.*(f.member);
  if (!f.legacy_key.empty()) j[std::string(f.legacy_key)] = d.*(f.member);
}

}  // namespace

nlohmann::json material_json(const Material& m) {
  const DerivedConstants d = derive(m);
  nlohmann::json j = {{"name", m.name}, {"units", "cgs"}};
  if (!m.contact_model.empty()) j["model"] = m.contact_model;
  for (const auto& f : material_fields()) j[std::string(f.key)] = m.*(f.member);
  // After the inputs: the resolved first_contact_energy replaces the input's "derive it" (< 0).
  for (const auto& f : derived_fields())
    if (f.recorded) put(j, f, d);
  return j;
}

nlohmann::json derived_json(const DerivedConstants& d) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : derived_fields()) put(j, f, d);
  return j;
}

}  // namespace sand
