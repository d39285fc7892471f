#!/usr/bin/env bash
# The bash completion of pbpr-batch and pbpr-viewer, driven as bash drives
# it (ctest completion_bash):
#   check_bash_completion.sh PBPR_BATCH BATCH_COMPLETION WORK_DIR [VIEWER_COMPLETION]
# Checks that the built script is what `pbpr-batch --help-completion bash`
# writes now, then what a line typed up to <TAB> completes to: subcommands,
# options, option values, built-in inputs and file and folder names.
set -u
batch=$1 batch_completion=$2 work=$3 viewer_completion=${4:-}
failures=0

if ! cmp -s <("$batch" --help-completion bash) "$batch_completion"; then
  echo "FAIL: $batch_completion is not what $batch --help-completion bash writes now: rebuild"
  failures=$((failures + 1))
fi
# shellcheck source=/dev/null
source "$batch_completion" || exit 1
complete -p pbpr-batch || exit 1
if [[ -n $viewer_completion ]]; then
  # shellcheck source=/dev/null
  source "$viewer_completion" || exit 1
  complete -p pbpr-viewer || exit 1
fi

# What bash sets before calling the completion function for LINE, typed up
# to its end, then the sorted replies on one line.
completions_of() {
  COMP_LINE=$1
  COMP_POINT=${#1}
  # COMP_WORDS as readline splits the line: at blanks and at the
  # COMP_WORDBREAKS characters ':' and '=', which become words of their own.
  local spaced=${1//:/ : }
  spaced=${spaced//=/ = }
  read -ra COMP_WORDS <<<"$spaced"
  [[ $1 == *' ' ]] && COMP_WORDS+=("")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  local spec function
  spec=$(complete -p "${COMP_WORDS[0]}")
  function=${spec#*-F }
  function=${function%% *}
  "$function" "${COMP_WORDS[0]}" "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
  if ((${#COMPREPLY[@]} > 0)); then printf '%s\n' "${COMPREPLY[@]}" | LC_ALL=C sort | paste -sd' '; else echo; fi
}

expect() {
  local got
  got=$(completions_of "$1")
  if [[ $got == "$2" ]]; then
    echo "ok: '$1<TAB>' -> '$got'"
  else
    echo "FAIL: '$1<TAB>' -> '$got', expected '$2'"
    failures=$((failures + 1))
  fi
}

mkdir -p "$work/scans/renders" || exit 1
: >"$work/scans/cloud.ply"
cd "$work" || exit 1

expect "pbpr-batch ren" "render"
expect "pbpr-batch " "compare convert formats gl-info info path paths render turntable"
expect "pbpr-batch --v" "--version"
expect "pbpr-batch render --eff" "--effect"
expect "pbpr-batch render --effect " "normal painterly points"
expect "pbpr-batch render --effect p" "painterly points"
expect "pbpr-batch render --effect=p" "painterly points"
expect "pbpr-batch render --backend " "auto egl osmesa"
expect "pbpr-batch render --style imp" "impasto"
expect "pbpr-batch render --palette-from noc" "nocturne"
expect "pbpr-batch turntable --palette-from har" "harvest"
expect "pbpr-batch render --colormap vir" "viridis"
expect "pbpr-batch render -k " "0 1 3 5 7"
expect "pbpr-batch render --width " ""
expect "pbpr-batch render --eye " ""
expect "pbpr-batch render -o x.png --st" "--stats --strict --strokes --style"
expect "pbpr-batch render --strokes " "anchored pixels"
expect "pbpr-batch turntable --strokes p" "pixels"
expect "pbpr-batch render --background t" "transparent"
expect "pbpr-batch render --tile-size " ""
expect "pbpr-batch render builtin:sc" "scene"
expect "pbpr-batch render --stats builtin:sp" "sphere"
expect "pbpr-batch render scans/cl" "scans/cloud.ply"
expect "pbpr-batch render scans/cloud.ply -o scans/" "scans/cloud.ply scans/renders"
expect "pbpr-batch turntable builtin:scene -o scans/" "scans/renders"
expect "pbpr-batch turntable --aov d" "depth"
expect "pbpr-batch path --camera-p" "--camera-path"
expect "pbpr-batch path --du" "--duration"
expect "pbpr-batch path --aov d" "depth"
expect "pbpr-batch path builtin:scene --camera-path scans/cl" "scans/cloud.ply"
expect "pbpr-batch path --sh" "--shard"
expect "pbpr-batch info --denoise s" "sor strong"
expect "pbpr-batch compare scans/cloud.ply scans/c" "scans/cloud.ply"
expect "pbpr-batch gl-info --" "--backend --help --json"
if [[ -n $viewer_completion ]]; then
  expect "pbpr-viewer --sty" "--style"
  expect "pbpr-viewer --style w" "watercolour"
  expect "pbpr-viewer builtin:" "dense: scene sphere"
  expect "pbpr-viewer --width " ""
  expect "pbpr-viewer --strokes a" "anchored"
fi

if ((failures > 0)); then
  echo "$failures completion checks failed"
  exit 1
fi
echo "all completion checks passed"
