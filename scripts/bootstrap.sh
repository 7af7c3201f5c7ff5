#!/usr/bin/env bash
# Installs what building and testing cohort needs on Debian 12 / Ubuntu 24.04, only where it is
# missing: the compiler and build tools included, Node.js for bundling the replay page and
# Chromium for its browser test; then the page's npm packages (npm ci in web/replay) when
# web/replay/node_modules is missing or older than its package-lock.json. Uses sudo when not run
# as root.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ cmake ninja-build pkg-config
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libeigen3-dev
  libfmt-dev  # the shortest digits of the CSV numbers (header-only use)
  libgtest-dev libgmock-dev
  pybind11-dev
  libhdf5-dev  # run.h5 (--format hdf5)
  python3-dev
  python3-numpy
  python3-pytest
  python3-matplotlib
  python3-h5py  # reading run.h5 (cohort.trajectory, the figures, the tests)
  python3-pandas  # the test that reads run.h5 into a DataFrame
  python3-distributed
  python3-venv
  python3-pip
  python3-setuptools
  python3-wheel
  nodejs chromium
  cyclonedds-dev cyclonedds-tools iproute2 procps
  openssl  # `cohort keys` (DDS Security keystores)
  # ROS 2's default middleware, for the test that reads and drives a run as a ROS 2 node would
  libfastrtps-dev libfastcdr-dev fastddsgen
)
# npm comes with some Node.js builds (NodeSource's) and is Debian's own package otherwise.
command -v npm >/dev/null || packages+=(npm)
# The lint step and the fuzz target (clang with its libFuzzer and OpenMP runtimes).
if [[ "${COHORT_LINT:-0}" == 1 ]]; then
  packages+=(clang-format clang-tidy git clang libclang-rt-dev libomp-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "bootstrap: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  echo "bootstrap: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The replay page's packages, exactly as locked. No install scripts (esbuild's binary comes in its
# platform package) and no browser download (the tests drive Debian's chromium).
installed=web/replay/node_modules/.package-lock.json
if [[ ! -f $installed || web/replay/package-lock.json -nt $installed ]]; then
  echo "bootstrap: npm ci in web/replay" >&2
  (cd web/replay && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
