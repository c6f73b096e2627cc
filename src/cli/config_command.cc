#include "cli/config_command.h"

#include <iostream>

#include "cli/common_options.h"
#include "config/config.h"

namespace fwuav {

CLI::App* AddConfigCommand(CLI::App& app, ConfigOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "config",
      "Print the configuration a run would use, as an editable TOML file. Its [sweep] section "
      "is read by `fwuav sweep` only (train, simulate and evaluate skip a file's [sweep] table)");
  cmd->add_option("--config", o.config_path, "TOML configuration file")->check(CLI::ExistingFile);
  cmd->add_option("--world", o.world, WorldHelp());
  cmd->add_option("--set", o.overrides, "Override one parameter, KEY=VALUE (repeatable)");
  cmd->add_flag("--list", o.list,
                "List every parameter with its type, default and unit (the sweep's too)");
  return cmd;
}

int RunConfigCommand(const ConfigOptions& o) {
  if (o.list) {
    std::cout << ConfigReference();
    return 0;
  }
  std::cout << ConfigToToml(LoadConfig(o.config_path, o.overrides, {}, o.world));
  return 0;
}

}  // namespace fwuav
