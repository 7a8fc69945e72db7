#!/usr/bin/env bash
# Installs every Debian package nlbtc needs to build, test, benchmark and fuzz.
# The one list of dependencies: README's setup command and CI both call it.
# Idempotent: run it again and it changes nothing.
#
#   scripts/install-deps.sh                  # build, test, benchmark, fuzz on this machine
#   scripts/install-deps.sh --cross-aarch64  # also: cross-compile for aarch64 and run under qemu
#                                            # (what CI uses; cmake/aarch64-linux-gnu.cmake)
set -euo pipefail
cross_aarch64=0
for arg in "$@"; do
  case "$arg" in
    --cross-aarch64) cross_aarch64=1 ;;
    *) echo "usage: $0 [--cross-aarch64]" >&2; exit 2 ;;
  esac
done
packages=(
  cmake ninja-build g++ make pkg-config
  flex bison libfl-dev
  libeigen3-dev libtinyxml2-dev libcli11-dev zlib1g-dev
  libedit-dev                # line editing and history at the interactive prompt
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes
  qemu-user                  # CI runs the CLI on an emulated CPU without AVX2 (and aarch64 programs)
  ccache                     # CI keeps compiled objects in its cache folder between runs
  # nlbtc serve (src/server): the HTTP server and JSON; chromium and node run the page's browser
  # test (tests/web/setup.sh installs puppeteer-core from its package-lock.json; no browser download)
  libcpp-httplib-dev nlohmann-json3-dev
  chromium nodejs
  # Speech input (issue 13, `nlbtc listen`): the PocketSphinx recognizer and its US English models (optional
  # at build time: without them nlbtc builds and says so), and espeak-ng + sox, which the tests and
  # bench/speech use to synthesize spoken commands.
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us espeak-ng sox
  # `nlbtc listen --mic` records from ALSA (optional at build time: without it --mic says what to install).
  # Native only: the aarch64 cross build finds no arm64 alsa.pc and builds --mic without it.
  libasound2-dev
  # `nlbtc train` reads the words a corpus's training utterances lack as words they hold through WordNet's files
  # (nn::WordMap; optional: without them it trains as before and says so).
  wordnet-base
)
# Debian's npm, unless a nodejs that bundles its own npm (NodeSource's conflicts with Debian's) is there.
if ! command -v npm > /dev/null; then packages+=(npm); fi
if [ "$cross_aarch64" = 1 ]; then
  # The target's libraries come from Debian's arm64 packages (multiarch);
  # Eigen and CLI11 are header-only and architecture-independent.
  packages+=(g++-aarch64-linux-gnu libtinyxml2-dev:arm64 zlib1g-dev:arm64 libfl-dev:arm64 libedit-dev:arm64
             libgtest-dev:arm64 libgmock-dev:arm64
             libcpp-httplib-dev:arm64)  # nlbtc serve; nlohmann-json is header-only (all architectures)
fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
if [ "$cross_aarch64" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  "${sudo_cmd[@]}" dpkg --add-architecture arm64
fi
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${packages[@]}"
