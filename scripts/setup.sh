#!/bin/sh
# Installs every Debian 12 package flexid needs to build, test and run (as root, or with sudo).
# Idempotent: packages already installed are left as they are.
set -eu
PACKAGES="build-essential cmake pkg-config git
  libeigen3-dev libceres-dev libopencv-dev libfftw3-dev liblapack-dev liblapacke-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 universal-ctags snakemake
  clang-14 libclang-rt-14-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  ffmpeg
  gnuplot-nox fonts-dejavu-core chromium"
# npm (the report's charting library is fetched at build time): Debian's only where none is installed
# (a machine's own Node.js, e.g. NodeSource's, brings its npm and conflicts with Debian's).
command -v npm >/dev/null 2>&1 || PACKAGES="$PACKAGES npm"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "flexid setup: installing$missing" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi
echo "flexid setup: all packages present" >&2
