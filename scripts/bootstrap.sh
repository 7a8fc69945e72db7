#!/usr/bin/env bash
# One command for a fresh Debian machine: install packages, build, and compile
# the example mission to BehaviorTree.CPP XML.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/nlbtc examples/mission.txt --emit xml -o examples/mission.out.xml
echo "wrote examples/mission.out.xml"
