// The bash completion of a program, from its CLI11 tables (help_export.h).
// The script needs bash alone (compgen, complete), not the bash-completion
// package's helpers; tests/check_bash_completion.sh drives it as bash does.

#include <cctype>
#include <sstream>

#include "common/help_export.h"
#include "common/help_export_detail.h"

namespace pbpr::app {

namespace {

// A string inside double quotes in bash.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\' || c == '$' || c == '`') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string functionName(const std::string& program) {
  std::string name = "_";
  for (char c : program) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

const char* kindWord(Complete c) {
  return c == Complete::Files ? "files" : c == Complete::Folders ? "folders" : "nothing";
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

// The arms of F_arg's case for one command ("" for the program itself): one
// per option that takes a value, one per positional (@0, @1, ...).
void writeArgumentArms(std::ostream& out, CLI::App& app, const std::string& command,
                       const std::string& fn) {
  int position = 0;
  for (CLI::Option* o : detail::shownOptions(app)) {
    if (!detail::takesValue(*o)) continue;
    std::vector<std::string> patterns;
    if (o->nonpositional()) {
      for (const std::string& s : o->get_snames()) patterns.push_back(quoted(command + " -" + s));
      for (const std::string& l : o->get_lnames()) patterns.push_back(quoted(command + " --" + l));
    } else {
      patterns.push_back(quoted(command + " @" + std::to_string(position++)));
    }
    const Completion c = detail::effectiveCompletion(*o);
    std::string arm;
    for (const std::string& p : patterns) arm += (arm.empty() ? "" : "|") + p;
    out << "    " << arm << ") " << fn << "_v=" << quoted(joinWords(c.values)) << " " << fn
        << "_k=" << kindWord(c.also) << " ;;\n";
  }
}

// Names a command's options go by, for "-<TAB>", and how many positionals
// it has.
std::string optionWords(CLI::App& app) {
  std::vector<std::string> words;
  for (CLI::Option* o : detail::shownOptions(app)) {
    for (const std::string& s : o->get_snames()) words.push_back("-" + s);
    for (const std::string& l : o->get_lnames()) words.push_back("--" + l);
  }
  return joinWords(words);
}

int positionalCount(CLI::App& app) {
  int n = 0;
  for (CLI::Option* o : detail::shownOptions(app))
    if (!o->nonpositional() && detail::takesValue(*o)) ++n;
  return n;
}

/// The header comment and FN_arg, which sets FN_v (an option's values) and
/// FN_k (what else completes) for an option of a command.
void writeArgumentFunction(std::ostream& out, CLI::App& app,
                           const std::vector<CLI::App*>& subcommands, const std::string& fn) {
  const std::string program = app.get_name();
  out << "# bash completion for " << program << ": written by '" << program
      << " --help-completion bash'\n# from the options --help shows. Needs bash alone, not the "
         "bash-completion package.\n\n"
      << "# Sets " << fn << "_v (the values) and " << fn
      << "_k (files, folders or nothing: what else\n# completes) for option $2 of command $1 (\"\" "
         "for the program itself, @N for its\n# N-th positional); fails for a flag or an unknown "
         "option.\n"
      << fn << "_arg() {\n  " << fn << "_v=\"\" " << fn << "_k=nothing\n  case \"$1 $2\" in\n";
  writeArgumentArms(out, app, "", fn);
  for (CLI::App* sub : subcommands) writeArgumentArms(out, *sub, sub->get_name(), fn);
  out << "    *) return 1 ;;\n  esac\n}\n\n";
}

/// FN_reply: the replies for VALUE (the word after PREFIX, e.g. "--effect="); bash
/// replaces only the part of the word after its last COMP_WORDBREAKS
/// character (":" of builtin:scene, "=" of --effect=points), so the replies
/// are cut to that part.
void writeReplyFunction(std::ostream& out, const std::string& fn) {
  out << "# COMPREPLY for value $2 of the word $3 ($1: what precedes the value in it).\n"
      << fn << "_reply() {\n"
      << "  local prefix=$1 value=$2 cur=$3 f i k=-1 IFS=$' \\t\\n'\n"
      << "  COMPREPLY=($(compgen -W \"$" << fn << "_v\" -- \"$value\"))\n"
      << "  case $" << fn << "_k in\n"
      << "    files) while IFS= read -r f; do COMPREPLY+=(\"$f\"); done < <(compgen -f -- "
         "\"$value\") ;;\n"
      << "    folders) while IFS= read -r f; do COMPREPLY+=(\"$f\"); done < <(compgen -d -- "
         "\"$value\") ;;\n"
      << "  esac\n"
      << "  [[ $" << fn << "_k != nothing ]] && compopt -o filenames 2>/dev/null\n"
      << "  local breaks=${COMP_WORDBREAKS-$' \\t\\n\"\\'><=;|&(:'}\n"
      << "  for ((i = 0; i < ${#cur}; i++)); do [[ $breaks == *\"${cur:i:1}\"* ]] && k=$i; done\n"
      << "  for i in \"${!COMPREPLY[@]}\"; do\n"
      << "    f=$prefix${COMPREPLY[i]}\n"
      << "    COMPREPLY[i]=${f:k+1}\n"
      << "  done\n"
      << "  return 0\n}\n\n";
}

/// FN, the function bash calls: finds the command and the word being
/// completed, and answers with subcommands, options or an option's values.
void writeCompletionFunction(std::ostream& out, CLI::App& app,
                             const std::vector<CLI::App*>& subcommands, const std::string& fn) {
  std::vector<std::string> subNames;
  for (CLI::App* sub : subcommands) subNames.push_back(sub->get_name());
  out << fn << "() {\n"
      << "  # The words up to the cursor, split at blanks (COMP_WORDS splits at ':' and '=' too).\n"
      << "  local line=${COMP_LINE-${COMP_WORDS[*]}}\n"
      << "  line=${line:0:${COMP_POINT-${#line}}}\n"
      << "  local -a words\n"
      << "  read -ra words <<<\"$line\"\n"
      << "  [[ -z $line || $line == *[[:space:]] ]] && words+=(\"\")\n"
      << "  local n=${#words[@]} cmd=\"\" opts=\"\" npos=0 pos=0 i w\n"
      << "  local cur=${words[n - 1]} prev=${words[n - 2]}\n"
      << "  local subs=" << quoted(joinWords(subNames)) << "\n"
      << "  # The subcommand, and how many positionals precede the cursor.\n"
      << "  for ((i = 1; i < n - 1; i++)); do\n"
      << "    w=${words[i]}\n"
      << "    if [[ $w == -* ]]; then\n"
      << "      [[ $w != *=* ]] && " << fn << "_arg \"$cmd\" \"$w\" && i=$((i + 1))\n"
      << "    elif [[ -z $cmd && -n $subs ]]; then\n"
      << "      cmd=$w\n"
      << "    else\n"
      << "      pos=$((pos + 1))\n"
      << "    fi\n"
      << "  done\n"
      << "  case $cmd in\n"
      << "    \"\") opts=" << quoted(optionWords(app)) << " npos=" << positionalCount(app)
      << " ;;\n";
  for (CLI::App* sub : subcommands) {
    out << "    " << quoted(sub->get_name()) << ") opts=" << quoted(optionWords(*sub))
        << " npos=" << positionalCount(*sub) << " ;;\n";
  }
  out << "    *) return 0 ;;\n"
      << "  esac\n"
      << "  COMPREPLY=()\n"
      << "  local opt=\"\" prefix=\"\" value=$cur\n"
      << "  if [[ $cur == -*=* ]]; then\n"
      << "    opt=${cur%%=*} prefix=${cur%%=*}= value=${cur#*=}\n"
      << "  elif ((n > 2)) && [[ $prev == -* && $prev != *=* ]]; then\n"
      << "    opt=$prev\n"
      << "  fi\n"
      << "  if [[ -n $opt ]] && " << fn << "_arg \"$cmd\" \"$opt\"; then\n"
      << "    :  # the option's value\n"
      << "  elif [[ -n $opt && $cur == -*=* ]]; then\n"
      << "    return 0  # a flag or an unknown option given a value\n"
      << "  elif [[ $cur == -* ]]; then\n"
      << "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
      << "    return 0\n"
      << "  elif [[ -z $cmd && -n $subs ]]; then\n"
      << "    COMPREPLY=($(compgen -W \"$subs\" -- \"$cur\"))\n"
      << "    return 0\n"
      << "  elif ((npos > 0)); then\n"
      << "    # Values past the last positional go to it (INPUT...).\n"
      << "    ((pos >= npos)) && pos=$((npos - 1))\n"
      << "    " << fn << "_arg \"$cmd\" \"@$pos\"\n"
      << "  else\n"
      << "    return 0\n"
      << "  fi\n"
      << "  " << fn << "_reply \"$prefix\" \"$value\" \"$cur\"\n"
      << "}\n\n"
      << "complete -F " << fn << " " << app.get_name() << "\n";
}

}  // namespace

std::string bashCompletion(CLI::App& app) {
  const std::string fn = functionName(app.get_name());
  const std::vector<CLI::App*> subcommands = detail::subcommandsOf(app);
  std::ostringstream out;
  writeArgumentFunction(out, app, subcommands, fn);
  writeReplyFunction(out, fn);
  writeCompletionFunction(out, app, subcommands, fn);
  return out.str();
}

}  // namespace pbpr::app
