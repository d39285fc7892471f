#pragma once
// The option tables as the man page and the completion read them
// (help_export.cpp): what --help shows, in its order.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/help_export.h"

namespace pbpr::app::detail {

/// The positionals, then the options, of `app` itself, as --help lists
/// them; not the hidden group ("").
std::vector<CLI::Option*> shownOptions(CLI::App& app);

/// The subcommands --help lists.
std::vector<CLI::App*> subcommandsOf(CLI::App& app);

/// Whether the option takes an argument (a flag takes none).
bool takesValue(const CLI::Option& option);

/// Whether it may be given several times, or (a positional) take several values.
bool repeatable(const CLI::Option& option);

/// "INT:INT in [1 - 16384]" as --help shows it: INT, and what checks it.
struct TypeParts {
  std::string base;    ///< TEXT, INT, FLOAT, UINT, FILE...
  std::string checks;  ///< the validators' descriptions, empty when none
};
TypeParts typeParts(const CLI::Option& option);

/// What the option's argument completes to: what completions() recorded, else the
/// values of a CLI::IsMember check, else file names for a plain TEXT and
/// nothing for a number or a checked form.
Completion effectiveCompletion(CLI::Option& option);

}  // namespace pbpr::app::detail
