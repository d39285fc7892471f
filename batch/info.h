#pragma once
// pbpr-batch info and formats.

#include "cli_util.h"

namespace pbpr::cli {

struct InfoArgs {
  InputArgs input;
  bool json = false;
};

/// Loads the inputs and prints what they hold (points, scans, bounds, the
/// formats' metadata), as text or one JSON object.
int runInfo(const InfoArgs& args);

struct FormatsArgs {
  bool json = false;
};

/// Prints the format table (pbpr::formats()).
int runFormats(const FormatsArgs& args);

}  // namespace pbpr::cli
