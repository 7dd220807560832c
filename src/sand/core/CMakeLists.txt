sand_add_stage(core nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt)
add_dependencies(sand_core sand_version)
