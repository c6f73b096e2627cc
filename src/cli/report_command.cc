#include "cli/report_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace fwuav {
namespace {

// The figure script: beside the sources this binary was built from (FWUAV_SOURCE_DIR, defined
// by src/cli/CMakeLists.txt), or FWUAV_PLOT_SCRIPT.
std::string PlotScript() {
  if (const char* env = std::getenv("FWUAV_PLOT_SCRIPT")) return env;
  return std::string(FWUAV_SOURCE_DIR) + "/scripts/fwuav_plot.py";
}

}  // namespace

PlotCommands AddPlotCommands(CLI::App& app, PlotOptions& o) {
  PlotCommands c;
  c.plot = app.add_subcommand(
      "plot",
      "The paper's figures (Figs. 2-6, PNG and PDF) from a sweep, train or evaluation folder");
  c.plot->add_option("DIR", o.dir, "Sweep, train or evaluation folder")->required();
  c.plot->add_option("--out", o.out, "Figure folder (default DIR/figures)");
  c.plot->add_flag("--report", o.report,
                   "Also write DIR/report.md (figures, tables, claims check)");
  c.report = app.add_subcommand(
      "report",
      "Figures plus DIR/report.md: configuration, sweep table, check of the paper's claims");
  c.report->add_option("DIR", o.dir, "Sweep, train or evaluation folder")->required();
  c.report->add_option("--out", o.out, "Figure folder (default DIR/figures)");
  return c;
}

int RunPlotCommand(const PlotOptions& o) {
  const std::string script = PlotScript();
  if (!std::filesystem::exists(script)) {
    throw std::runtime_error("the figure script " + script + " is missing (set FWUAV_PLOT_SCRIPT)");
  }
  // Debian's python3 has Debian's matplotlib; a python3 earlier in PATH (pyenv, venv) may not.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> args = {python, script, o.dir};
  if (o.out) args.insert(args.end(), {"--out", *o.out});
  if (o.report) args.push_back("--report");
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  ::execvp(argv[0], argv.data());
  throw std::runtime_error("cannot run " + python + ": " + std::strerror(errno));
}

}  // namespace fwuav
