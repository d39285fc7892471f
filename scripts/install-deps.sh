#!/usr/bin/env bash
# Installs the Debian 12 packages libpbpr needs, only those that are missing.
# Idempotent: a second run with everything present does nothing but check.
# Runs as root, or through sudo when not root.
#
#   install-deps.sh [GROUP...]   groups: build (the default: what `make test`
#                                and `make demo` need; Slurm and Munge for
#                                the scheduler test, which starts daemons of
#                                its own, and yaml for the Kubernetes
#                                example's), fuzz (clang and
#                                libFuzzer, for `make fuzz`)
#
# The sanitizer trees (`make sanitize`, `make tsan`) use GCC's runtimes,
# which build-essential already brings: they need no group of their own.
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config python3
  libpcl-dev
  libopencv-dev libopencv-contrib-dev
  libosmesa6-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libglfw3-dev libglm-dev libimgui-dev python3-glad
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libpugixml-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-hypothesis python3-jsonschema
  xvfb xauth
  slurm-wlm munge python3-yaml
)
fuzz_packages=(clang-14 libfuzzer-14-dev)

groups=("$@")
[ ${#groups[@]} -eq 0 ] && groups=(build)
packages=()
for g in "${groups[@]}"; do
  case "$g" in
    build) packages+=("${build_packages[@]}") ;;
    fuzz) packages+=("${fuzz_packages[@]}") ;;
    *) echo "install-deps: unknown group '$g' (known: build fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present (${groups[*]})" >&2
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
start=$(date +%s)
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done in $(( $(date +%s) - start )) s" >&2
