#!/bin/sh
# The 90-epoch training benchmark: wall time and peak RSS of `nlbtc train`
# with default settings (the paper's: 90 epochs, hidden 200, batch 20, ...) on
# the published seed training set, then the trained model's exact match on
# the seed test set against the published and the audited labels. Google
# Benchmark cannot measure a whole process's peak RSS, hence a script.
#
#   bench/nn/train_90_epochs.sh [BUILD_DIR] [extra nlbtc train flags]
#
# e.g. `bench/nn/train_90_epochs.sh build --corrections data/corrections/train.tsv`
# trains on the audited labels instead. Takes about 2 minutes on 2 cores.
# One model (`--ensemble 1`), so the figures stay comparable with PyTorch's;
# pass `--ensemble 3` (the default of `nlbtc train`) to time the ensemble.
set -eu
cd "$(dirname "$0")/../.."
build=${1:-build}
[ $# -gt 0 ] && shift
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
/usr/bin/time -f "wall %e s, peak RSS %M KB" -o "$out/time" \
  "$build/nlbtc" train --train data/seed/train_data.txt --out "$out/model.nlbtc" --ensemble 1 --cell gru "$@" 2> "$out/log" || {
  cat "$out/log" >&2
  exit 1
}
grep "wrote" "$out/log"
echo "training: $(cat "$out/time")"
echo "published test labels: $("$build/nlbtc" eval --unconstrained --model "$out/model.nlbtc" data/seed/test_data.txt 2>/dev/null | head -n 1)"
echo "audited test labels:   $("$build/nlbtc" eval --unconstrained --model "$out/model.nlbtc" data/seed/test_data.txt \
  --corrections data/corrections/test.tsv 2>/dev/null | head -n 1)"
