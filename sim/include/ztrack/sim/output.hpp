// Files a run leaves behind: log.csv, summary.json, the compare table, and the plots
// (drawn by sim/plot/*.py through python3 + matplotlib, skipped with a warning if absent).
#pragma once

#include <string>
#include <vector>

#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

/// Writes DIR/log.csv: a header row then one row per control step, %.9g; false on I/O error.
bool write_log_csv(const std::string& path, const std::vector<LogRow>& rows);

/// Writes summary.json (figures of `sum`, plus the scenario's waypoints for the plots).
bool write_summary_json(const std::string& path, const Summary& sum, const Scenario& s);

/// The compare table as Markdown (controller, final error, max error last 5 s, RMS, settle time).
std::string compare_table_markdown(const std::vector<Summary>& rows);
/// The same table with a "scalar" column after the controller (compare --scalars).
std::string compare_table_markdown_by_scalar(const std::vector<Summary>& rows);

/// A python3 interpreter that can import matplotlib ($ZTRACK_PYTHON, /usr/bin/python3,
/// python3), or "" if none.
std::string find_plot_python();

/// Runs sim/plot/<script> with the arguments; false (and a warning on stderr) if python or
/// matplotlib is missing or the script fails.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

/// Creates a directory and its parents; false on failure.
bool make_dirs(const std::string& dir);

}  // namespace sim
}  // namespace ztrack
