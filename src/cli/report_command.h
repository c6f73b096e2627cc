#ifndef FWUAV_CLI_REPORT_COMMAND_H_
#define FWUAV_CLI_REPORT_COMMAND_H_

// `fwuav plot` and `fwuav report`: the figures (and report.md) of a run folder, drawn by
// scripts/fwuav_plot.py, which this process becomes (exec).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace fwuav {

struct PlotOptions {
  std::string dir;                 // a sweep, train or evaluation folder
  std::optional<std::string> out;  // figure folder (default DIR/figures)
  bool report = false;             // also DIR/report.md
};

struct PlotCommands {
  CLI::App* plot;
  CLI::App* report;  // plot with report = true
};

// Declares the `plot` and `report` subcommands on `app`; both fill `o`.
PlotCommands AddPlotCommands(CLI::App& app, PlotOptions& o);

// Replaces this process with the figure script; returns only by throwing (exit 1).
int RunPlotCommand(const PlotOptions& o);

}  // namespace fwuav

#endif  // FWUAV_CLI_REPORT_COMMAND_H_
