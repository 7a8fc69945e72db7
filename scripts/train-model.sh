#!/bin/sh
# Reproduces model/robot.nlbtc from data/: the published training set with the
# audited label corrections applied (data/corrections/train.tsv), plus the
# generated construct corpus (data/generated/train.tsv: fallback, repeat,
# retry, routine calls and recombined sequences; its held-out twin is never
# trained on), utterances normalised as the front end does at run time.
# Default settings (Dong & Lapata 2016: hidden 200, dropout 0.5, RMSProp lr
# 0.01 x0.98/epoch, batch 20, clip 5, 90 epochs; bidirectional encoder, chosen
# on a 10% dev split of the seed training set), seed 1, 2 threads, one model
# (`--ensemble 1 --cell gru`: the shipped model predates ensembles and LSTM cells, now the defaults of
# `nlbtc train`). Training is deterministic for a given seed and thread count.
#
#   scripts/train-model.sh [BUILD_DIR] [extra nlbtc train flags]
#
# BUILD_DIR defaults to ./build (it must contain the nlbtc binary).
set -eu
cd "$(dirname "$0")/.."
build=${1:-build}
[ $# -gt 0 ] && shift
exec "$build/nlbtc" train \
  --train data/seed/train_data.txt \
  --corrections data/corrections/train.tsv \
  --also data/generated/train.tsv \
  --normalize-text \
  --out model/robot.nlbtc \
  --seed 1 --threads 2 --ensemble 1 --cell gru "$@"
