#!/usr/bin/env bash
# Installs every Debian package nlbtc needs to build, test, benchmark and fuzz.
# The one list of dependencies: README's setup command and CI both call it.
set -euo pipefail
packages=(
  cmake ninja-build g++ make pkg-config
  flex bison libfl-dev
  libeigen3-dev libtinyxml2-dev libcli11-dev zlib1g-dev
  libedit-dev                # line editing and history at the interactive prompt
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes
)
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${packages[@]}"
