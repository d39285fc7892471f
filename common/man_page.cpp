// The man page of a program, from its CLI11 tables (help_export.h): roff
// for man(7), checked with `groff -man -Tutf8 -ww` (tests/check_man_page.cmake).

#include <pbpr/version.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "common/help_export.h"
#include "common/help_export_detail.h"

namespace pbpr::app {

namespace {

// One Unicode character as groff's \[uXXXX]: groff reads its input as
// Latin-1 unless told otherwise, so anything beyond ASCII is spelt out.
std::string unicodeEscape(std::uint32_t code) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "\\[u%04X]", static_cast<unsigned>(code));
  return buffer;
}

// Text as roff reads it literally: backslashes as \e, hyphens as \- (so that
// options copy as ASCII minus signs), UTF-8 as \[uXXXX], and \& before a
// line's leading . or ' (which would start a request).
std::string escape(std::string_view text) {
  std::string out;
  bool lineStart = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (lineStart && (c == '.' || c == '\'')) out += "\\&";
    lineStart = c == '\n';
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else if (c < 0x80) {
      out += static_cast<char>(c);
    } else {
      // A UTF-8 sequence: its length from the lead byte; a malformed one
      // shows as U+FFFD rather than bytes groff would warn about.
      const int length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
      std::uint32_t code = length == 4 ? c & 0x07u : length == 3 ? c & 0x0Fu : c & 0x1Fu;
      bool ok = length > 1 && i + static_cast<std::size_t>(length) <= text.size();
      for (int k = 1; ok && k < length; ++k) {
        const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
        ok = (next & 0xC0u) == 0x80u;
        code = (code << 6) | (next & 0x3Fu);
      }
      out += unicodeEscape(ok ? code : 0xFFFDu);
      if (ok) i += static_cast<std::size_t>(length - 1);
    }
  }
  return out;
}

std::string bold(std::string_view text) {
  return "\\fB" + escape(text) + "\\fR";
}
std::string italic(std::string_view text) {
  return "\\fI" + escape(text) + "\\fR";
}

// A help line as a sentence: with its full stop.
std::string sentence(std::string text) {
  if (!text.empty() && text.back() != '.') text += '.';
  return text;
}

std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// "pbpr-batch: headless ..." -> "headless ...": the NAME line's summary.
std::string summaryOf(const CLI::App& app) {
  const std::string d = app.get_description();
  const std::string prefix = app.get_name() + ": ";
  return d.compare(0, prefix.size(), prefix) == 0 ? d.substr(prefix.size()) : d;
}

// An option's names and argument as the list shows them: \-o, \-\-output TEXT.
std::string optionHeader(CLI::Option& o) {
  if (!o.nonpositional()) return italic(o.get_name()) + (detail::repeatable(o) ? "..." : "");
  std::vector<std::string> names;
  for (const std::string& s : o.get_snames()) names.push_back(bold("-" + s));
  for (const std::string& l : o.get_lnames()) names.push_back(bold("--" + l));
  std::string header = join(names, ", ");
  if (detail::takesValue(o)) header += " " + italic(detail::typeParts(o).base);
  return header;
}

// What CLI11 knows of the option beyond its help line: required, default,
// values, checks, repeatable, environment variable.
std::vector<std::string> optionFacts(CLI::Option& o) {
  std::vector<std::string> facts;
  if (o.get_required()) facts.push_back("Required.");
  if (!detail::takesValue(o)) return facts;
  if (!o.get_default_str().empty()) facts.push_back("Default: " + bold(o.get_default_str()) + ".");
  // A positional's help says what it takes, in words ("builtin:NAME").
  const Completion c = detail::effectiveCompletion(o);
  if (!c.values.empty() && o.nonpositional()) {
    std::vector<std::string> values;
    for (const std::string& v : c.values) values.push_back(bold(v));
    const char* also = c.also == Complete::Files     ? ", or a file"
                       : c.also == Complete::Folders ? ", or a folder"
                                                     : "";
    facts.push_back("Values: " + join(values, ", ") + also + ".");
  }
  // CLI::Range says "INT in [1 - 16384]"; CLI::IsMember "{a,b}", which the
  // values above already say; other checks their form ("X,Y,Z").
  const detail::TypeParts t = detail::typeParts(o);
  const std::string rangePrefix = t.base + " in ";
  if (t.checks.compare(0, rangePrefix.size(), rangePrefix) == 0) {
    facts.push_back("Range: " + escape(t.checks.substr(rangePrefix.size())) + ".");
  } else if (t.checks == "NONNEGATIVE" || t.checks == "POSITIVE") {
    // CLI::NonNegativeNumber and CLI::PositiveNumber.
    facts.push_back(t.checks == "POSITIVE" ? "Range: above 0." : "Range: 0 or more.");
  } else if (!t.checks.empty() && !(t.checks.front() == '{' && !c.values.empty())) {
    facts.push_back("Form: " + escape(t.checks) + ".");
  }
  if (detail::repeatable(o))
    facts.push_back(o.nonpositional() ? "Repeatable." : "Takes several values.");
  if (!o.get_envname().empty())
    facts.push_back("From $" + escape(o.get_envname()) + " when not given.");
  return facts;
}

void writeOptionList(std::ostream& out, CLI::App& app) {
  for (CLI::Option* o : detail::shownOptions(app)) {
    out << ".TP\n" << optionHeader(*o) << "\n" << escape(sentence(o->get_description())) << "\n";
    const std::vector<std::string> facts = optionFacts(*o);
    if (!facts.empty()) out << ".br\n" << join(facts, " ") << "\n";
  }
}

// One synopsis line: PROGRAM [SUBCOMMAND] [OPTIONS], the required options,
// the positionals.
std::string synopsisLine(const std::string& command, CLI::App& app) {
  std::string line = ".B " + escape(command) + "\n[" + italic("OPTIONS") + "]";
  for (CLI::Option* o : detail::shownOptions(app)) {
    if (o->nonpositional()) {
      if (!o->get_required()) continue;
      const std::string name =
          o->get_snames().empty() ? "--" + o->get_lnames().front() : "-" + o->get_snames().front();
      line += " " + bold(name);
      if (detail::takesValue(*o)) line += " " + italic(detail::typeParts(*o).base);
    } else {
      const std::string item = italic(o->get_name()) + (detail::repeatable(*o) ? "..." : "");
      line += " " + (o->get_required() ? item : "[" + item + "]");
    }
  }
  return line + "\n";
}

std::string footerNotes(const CLI::App& app) {
  // The footer's lines, less the exit codes and environment, which have
  // their own sections.
  std::string notes;
  std::istringstream lines(app.get_footer());
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.rfind("Exit codes:", 0) == 0 || line.rfind("Environment:", 0) == 0)
      continue;
    notes += ".PP\n" + escape(line) + "\n";
  }
  return notes;
}

}  // namespace

std::string manPage(CLI::App& app, const Manual& manual) {
  const std::string name = app.get_name();
  const std::vector<CLI::App*> subcommands = detail::subcommandsOf(app);
  std::ostringstream out;
  out << ".\\\" Generated by '" << name << " --help-man' from the options --help shows.\n"
      << ".TH " << escape(upper(name)) << " 1 \"\" \"pbpr " << escape(kVersionString)
      << "\" \"User Commands\"\n"
      // No hyphenation, ragged right: option names and paths stay whole.
      << ".nh\n.ad l\n"
      << ".SH NAME\n"
      << escape(name) << " \\- " << escape(summaryOf(app)) << "\n"
      << ".SH SYNOPSIS\n";
  if (subcommands.empty()) {
    out << synopsisLine(name, app);
  } else {
    out << ".B " << escape(name) << "\n[" << italic("OPTIONS") << "] " << italic("SUBCOMMAND")
        << " [" << italic("OPTIONS") << "]\n";
    for (CLI::App* sub : subcommands)
      out << ".br\n" << synopsisLine(name + " " + sub->get_name(), *sub);
  }
  out << ".SH DESCRIPTION\n";
  if (manual.description.empty()) out << escape(summaryOf(app)) << "\n";
  for (std::size_t i = 0; i < manual.description.size(); ++i)
    out << (i > 0 ? ".PP\n" : "") << escape(manual.description[i]) << "\n";
  out << footerNotes(app) << ".SH OPTIONS\n";
  writeOptionList(out, app);
  if (!subcommands.empty()) {
    out << ".SH SUBCOMMANDS\n";
    for (CLI::App* sub : subcommands) {
      out << ".SS \"" << escape(name + " " + sub->get_name()) << "\"\n"
          << escape(sentence(sub->get_description())) << "\n";
      writeOptionList(out, *sub);
    }
  }
  out << ".SH \"EXIT STATUS\"\n"
      << ".TP\n.B 0\nSuccess.\n"
      << ".TP\n.B 1\nA runtime or input-data error: a file that cannot be read or written, bad "
         "data, no GL context or display.\n"
      << ".TP\n.B 2\nA usage error: an unknown option, a bad value, a missing argument.\n"
      << ".PP\nErrors and logs go to standard error; standard output carries only the output "
         "asked for.\n";
  if (!manual.environment.empty()) {
    out << ".SH ENVIRONMENT\n";
    for (const auto& [variable, meaning] : manual.environment)
      out << ".TP\n" << bold(variable) << "\n" << escape(meaning) << "\n";
  }
  if (!manual.examples.empty()) {
    out << ".SH EXAMPLES\n";
    for (const auto& [command, meaning] : manual.examples)
      out << ".TP\n" << bold(command) << "\n" << escape(meaning) << "\n";
  }
  if (!manual.seeAlso.empty()) {
    out << ".SH \"SEE ALSO\"\n";
    std::vector<std::string> refs;
    for (const std::string& ref : manual.seeAlso) {
      // "pbpr-viewer(1)" as \fBpbpr\-viewer\fR(1); anything else as text.
      const std::size_t paren = ref.find('(');
      refs.push_back(paren == std::string::npos
                         ? escape(ref)
                         : bold(ref.substr(0, paren)) + escape(ref.substr(paren)));
    }
    out << join(refs, ",\n") << "\n";
  }
  return out.str();
}

}  // namespace pbpr::app
