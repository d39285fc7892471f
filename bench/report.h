#pragma once
// pbpr-bench's reporting: the measurements as the plain table with its ratio
// lines (the paper's figures against ours), as the JSON document, and as
// the scale plot (plot.h) of such a document.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "measure.h"

namespace pbpr::bench {

/// The JSON document: {"rows", "machine", "paper", "coherence", "paths"} and, with
/// scale rows, "scale". Printed with --json, drawn with --plot.
nlohmann::json reportJson(const Measurements& m, const Args& args, const ScalePlan& plan);

/// The plain report: the GL line, the table, the ratio lines, the
/// coherence lines, and what was not measured.
void printReport(const Measurements& m, const Args& args, std::ostream& out);

/// The plot of a run's JSON document (this run's, or a saved one): the
/// scale rows' median and first frames against points, per point path.
void writePlot(const std::string& path, const nlohmann::json& doc);

/// --plot-from: the plot of the saved document args.plotFrom into
/// args.plot, nothing measured; throws UsageError or Error.
void replot(const Args& args);

}  // namespace pbpr::bench
