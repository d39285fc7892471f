#pragma once
// A program's man page and bash completion, written from its CLI11 option
// tables, the ones --help prints, so that neither can drift from --help:
// `PROGRAM --help-man` prints roff (man(7)), `PROGRAM --help-completion bash`
// a bash completion script (runMain answers both before parsing). The build
// writes them into build/man/ and build/completion/ (cmake/PbprHelpExports.cmake).

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

namespace pbpr::app {

/// What an option's argument (or a positional) completes to besides its
/// values: nothing, file names or folder names.
enum class Complete { Nothing, Files, Folders };

/// Records the values an option takes (its enum names) for the completion
/// and the man page, and whether a file or folder name completes too:
/// `option->check(completions({"a", "b"}))`. The validator accepts
/// everything and has no description: what the option accepts and its
/// --help line stay as they were. Without it, a TEXT argument completes to
/// file names and a number to nothing.
CLI::Validator completions(const std::vector<std::string>& values,
                           Complete also = Complete::Nothing);
CLI::Validator completions(Complete what);

/// What `completions` recorded for `option`, if anything.
struct Completion {
  bool given = false;
  std::vector<std::string> values;
  Complete also = Complete::Nothing;
};
Completion completionOf(CLI::Option& option);

/// What a man page says beyond the option tables.
struct Manual {
  /// DESCRIPTION: paragraphs; the app's description when empty.
  std::vector<std::string> description;
  /// ENVIRONMENT: a variable and what it does.
  std::vector<std::pair<std::string, std::string>> environment;
  /// EXAMPLES: a command line and what it does.
  std::vector<std::pair<std::string, std::string>> examples;
  /// SEE ALSO, e.g. "pbpr-viewer(1)".
  std::vector<std::string> seeAlso;
};

/// The man page of `app` (section 1): NAME, SYNOPSIS, DESCRIPTION, OPTIONS,
/// one OPTIONS list a subcommand with each option's type, default, range and
/// values, EXIT STATUS (0, 1, 2), ENVIRONMENT, EXAMPLES, SEE ALSO. Options in the
/// hidden group ("") are left out, as --help leaves them out.
std::string manPage(CLI::App& app, const Manual& manual);

/// A bash completion script for `app`: subcommands, options, option values
/// and file names (see completions()). Needs bash alone, not bash-completion.
std::string bashCompletion(CLI::App& app);

/// Answers `--help-man` and `--help-completion bash` (argv[1], the only
/// argument): prints on stdout and returns the exit code; returns -1 when
/// argv asks for neither.
int answerHelpExport(CLI::App& app, int argc, char** argv, const Manual& manual);

}  // namespace pbpr::app
