#!/bin/sh
# Installs the Debian 12 packages cornering builds, tests and plots with (and
# its Python module: pybind11, numpy, pytest, matplotlib).
# Nothing is downloaded but Debian's own packages. Uses sudo when not root.
set -eu
packages="cmake make g++ libeigen3-dev libsundials-dev libcli11-dev catch2 libtomlplusplus-dev
          libbenchmark-dev gnuplot-nox pkgconf parallel
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib"
if [ "$(id -u)" -ne 0 ]; then
  as_root=sudo
else
  as_root=
fi
missing=$(dpkg-query -W -f='${Status} ${Package}\n' $packages 2>/dev/null | grep -v "^install ok installed" || true)
count=$(dpkg-query -W -f='${Status}\n' $packages 2>/dev/null | grep -c "^install ok installed" || true)
if [ "$count" -eq "$(echo $packages | wc -w)" ] && [ -z "$missing" ]; then
  echo "install-deps: every package is installed already"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
$as_root apt-get update -qq
# shellcheck disable=SC2086
$as_root apt-get install -y -qq --no-install-recommends $packages
