# config layer: the run configuration (defaults <- TOML file <- --set overrides), its
# validation, and its JSON / TOML / reference-table forms.
add_library(fwuav_config STATIC
  config.cc
  config_registry.cc
)
target_include_directories(fwuav_config PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fwuav_config
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus
)

fwuav_test(config_test config_test.cc LIBS fwuav_config)
fwuav_test(config_registry_test config_registry_test.cc LIBS fwuav_config)
