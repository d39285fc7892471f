// What the man page and the completion share: the recorded completions and
// the options as --help lists them (help_export.h, help_export_detail.h).

#include "common/help_export.h"

#include <iostream>

#include "common/help_export_detail.h"

namespace pbpr::app {

namespace {

// What completions() records travels with the option, as the name of a validator
// that accepts everything and has no description (so --help is unchanged):
// kTag, the kind, then the values, each on its own line.
constexpr const char* kTag = "pbpr-complete";

const char* kindName(Complete c) {
  switch (c) {
    case Complete::Files: return "files";
    case Complete::Folders: return "folders";
    case Complete::Nothing: break;
  }
  return "nothing";
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

CLI::Validator completions(const std::vector<std::string>& values, Complete also) {
  std::string name = std::string(kTag) + "\n" + kindName(also);
  for (const std::string& v : values) name += "\n" + v;
  return CLI::Validator([](std::string&) { return std::string(); }, "", name);
}

CLI::Validator completions(Complete what) {
  return completions({}, what);
}

Completion completionOf(CLI::Option& option) {
  Completion c;
  for (int i = 0;; ++i) {
    CLI::Validator* v = nullptr;
    try {
      v = option.get_validator(i);
    } catch (const CLI::OptionNotFound&) {
      break;
    }
    const std::vector<std::string> lines = splitLines(v->get_name());
    if (lines.size() < 2 || lines[0] != kTag) continue;
    c.given = true;
    c.also = lines[1] == "files"     ? Complete::Files
             : lines[1] == "folders" ? Complete::Folders
                                     : Complete::Nothing;
    c.values.assign(lines.begin() + 2, lines.end());
  }
  return c;
}

namespace detail {

std::vector<CLI::Option*> shownOptions(CLI::App& app) {
  // --help lists the positionals first, then the options, each in the order
  // they were added; the hidden group ("") not at all.
  std::vector<CLI::Option*> positionals, options;
  for (CLI::Option* o : app.get_options()) {
    if (o->get_group().empty()) continue;
    (o->nonpositional() ? options : positionals).push_back(o);
  }
  positionals.insert(positionals.end(), options.begin(), options.end());
  return positionals;
}

std::vector<CLI::App*> subcommandsOf(CLI::App& app) {
  return app.get_subcommands([](CLI::App* sub) { return !sub->get_group().empty(); });
}

bool takesValue(const CLI::Option& option) {
  return option.get_items_expected_max() > 0;  // a flag expects none
}

bool repeatable(const CLI::Option& option) {
  return option.get_expected_max() >= CLI::detail::expected_max_vector_size;
}

TypeParts typeParts(const CLI::Option& option) {
  const std::string full = option.get_type_name();
  TypeParts t;
  const std::size_t colon = full.find(':');
  t.base = full.substr(0, colon);
  if (colon != std::string::npos) t.checks = full.substr(colon + 1);
  return t;
}

Completion effectiveCompletion(CLI::Option& option) {
  Completion c = completionOf(option);
  if (c.given) return c;
  const TypeParts t = typeParts(option);
  // CLI::IsMember describes itself as {a,b,c}: those are the values.
  if (t.checks.size() > 2 && t.checks.front() == '{' && t.checks.back() == '}') {
    const std::string list = t.checks.substr(1, t.checks.size() - 2);
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(',', start), list.size());
      c.values.push_back(list.substr(start, end - start));
      start = end + 1;
    }
    return c;
  }
  // A plain string (or a FILE) is most often a path; a number or a checked
  // form (X,Y,Z) never is.
  if (t.checks.empty() && (t.base == "TEXT" || t.base == "FILE" || t.base.empty()))
    c.also = Complete::Files;
  return c;
}

}  // namespace detail

int answerHelpExport(CLI::App& app, int argc, char** argv, const Manual& manual) {
  if (argc < 2) return -1;
  const std::string flag = argv[1];
  if (flag == "--help-man" && argc == 2) {
    std::cout << manPage(app, manual);
    return std::cout.flush() ? 0 : 1;
  }
  if (flag == "--help-completion") {
    if (argc != 3 || std::string(argv[2]) != "bash") {
      std::cerr << app.get_name() << ": --help-completion takes one shell: bash\n";
      return 2;
    }
    std::cout << bashCompletion(app);
    return std::cout.flush() ? 0 : 1;
  }
  return -1;
}

}  // namespace pbpr::app
