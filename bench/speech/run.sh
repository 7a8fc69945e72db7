#!/usr/bin/env bash
# The spoken test set: commands of the development set data/eval/operator_commands.tsv (every in-scope
# category but "casual", whose typos nobody says), synthesized with espeak-ng in two voices at two speeds,
# converted to 16 kHz mono with sox, recognized (speech_bench: WER, real-time factor, memory), then the
# transcripts compiled and scored as trees (`nlbtc score`) against the same commands typed.
# None of these sentences is in the speech LM's training text (data/speech/, the corpora).
#
#   bench/speech/run.sh [BUILD_DIR] [OUT_DIR]     (default build, /tmp/nlbtc-speech-bench)
#
# Environment: NLBTC_BENCH_VOICES (espeak-ng voices; "flite:NAME" for a flite voice, e.g. flite:slt),
# NLBTC_BENCH_SPEEDS (words per minute; for flite, 155 is its own pace), NLBTC_BENCH_COMMANDS (another set in
# the same format, e.g. data/eval/operator_commands_2.tsv for tuning), NLBTC_BENCH_EVERY=N (every Nth command
# only), NLBTC_BENCH_ARGS (more speech_bench flags: --setting -lw=8, --noise-floor 25, --warps ...),
# NLBTC_BENCH_SYNTHESIZE_ONLY=1 (make the WAVs and list.tsv, recognize nothing).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-/tmp/nlbtc-speech-bench}
voices=${NLBTC_BENCH_VOICES:-"en-us en-us+f2"}
speeds=${NLBTC_BENCH_SPEEDS:-"140 175"}
commands=${NLBTC_BENCH_COMMANDS:-data/eval/operator_commands.tsv}
every=${NLBTC_BENCH_EVERY:-1}
mkdir -p "$out/wav"
nlbtc="$build/nlbtc"
bench="$build/bench/speech/speech_bench"

# category<TAB>typed<TAB>FLU<TAB>FRD of the test set.
grep -v -P '^(#|casual\t|refuse\t)' "$commands" | awk -v every="$every" '(NR - 1) % every == 0' > "$out/typed.tsv"
cut -f2 "$out/typed.tsv" | "$bench" --spoken-form > "$out/spoken.txt"
# espeak-ng is given the commas (it pauses there, as a person does); the reference words have none.
cut -f2 "$out/typed.tsv" | "$bench" --spoken-form-with-pauses > "$out/said.txt"
paste <(cut -f1 "$out/typed.tsv") "$out/spoken.txt" <(cut -f3- "$out/typed.tsv") > "$out/spoken.tsv"
# Perfect recognition: the spoken words as listen would compile them (numbers as digits, pauses as commas).
paste <(cut -f1 "$out/typed.tsv") <("$bench" --command-form < "$out/said.txt") <(cut -f3- "$out/typed.tsv") \
  > "$out/perfect.tsv"
echo "test set: $(wc -l < "$out/typed.tsv") commands x voices ($voices) x speeds ($speeds)"

: > "$out/list.tsv"
n=0
while IFS=$'\t' read -r said category spoken flu frd; do
  n=$((n + 1))
  for voice in $voices; do
    for speed in $speeds; do
      name=${voice//+/_}
      wav="$out/wav/$n-${name//:/_}-$speed.wav"
      if [ ! -s "$wav" ]; then
        case $voice in
          flite:*) flite -voice "${voice#flite:}" --setf duration_stretch="$(echo "155 / $speed" | bc -l)" \
                     -t "$said" -o "$out/raw.wav" ;;
          *) espeak-ng -v "$voice" -s "$speed" -w "$out/raw.wav" "$said" ;;
        esac
        sox -R -q -V1 "$out/raw.wav" -r 16000 -c 1 -b 16 "$wav" pad 0.3 0.3
      fi
      printf '%s\t%s\t%s\t%s\t%s\n' "$wav" "$spoken" "$category" "$flu" "$frd" >> "$out/list.tsv"
    done
  done
done < <(paste "$out/said.txt" "$out/spoken.tsv")

[ -n "${NLBTC_BENCH_SYNTHESIZE_ONLY:-}" ] && exit 0

echo "== recognition (speech_bench)"
# As `nlbtc listen` does: the N best hypotheses judged by the compiler (nlbtc::speech::choose_command).
# shellcheck disable=SC2086  # NLBTC_BENCH_ARGS is a list of flags
# The adapted means beside the model, as listen takes them (NLBTC_BENCH_ARGS="--acoustic-means none": without).
means=none
[ -f model/robot.means ] && means=model/robot.means
"$bench" --lm model/robot.lm --dict model/robot.dic --acoustic-means "$means" --list "$out/list.tsv" --out "$out/heard.tsv" ${NLBTC_BENCH_ARGS:-} \
  ${NLBTC_BENCH_MIN_CONFIDENCE:+--min-confidence "$NLBTC_BENCH_MIN_CONFIDENCE"} --alternatives "${NLBTC_BENCH_ALTERNATIVES:-10}" --alternatives-out "$out/alternatives.tsv" \
  2> "$out/misheard.txt" | tee "$out/recognition.txt"

# Heard rows as a score set: an unusable transcript (low confidence, nothing heard) compiles nothing,
# which `nlbtc score` counts as a miss ("in-scope wrongly refused": the words "nothing heard" are refused).
awk -F'\t' -v OFS='\t' '{ u = ($3 == "command") ? $2 : "nothing heard"; print $6, u, $7, $8 }' \
  "$out/heard.tsv" > "$out/heard_score.tsv"
for voice in $voices; do
  name=${voice//+/_}; name=${name//:/_}
  grep -E -- "/[0-9]+-$name-[0-9]+\.wav	" "$out/heard.tsv" | awk -F'\t' -v OFS='\t' \
    '{ u = ($3 == "command") ? $2 : "nothing heard"; print $6, u, $7, $8 }' > "$out/heard_$name.tsv"
done
echo "== trees, typed (the commands as written)";           "$nlbtc" score "$out/typed.tsv"  > "$out/score_typed.txt" || true;  head -1 "$out/score_typed.txt"
echo "== trees, perfect recognition (the spoken words, digits)"; "$nlbtc" score "$out/perfect.tsv" > "$out/score_perfect.txt" || true; head -1 "$out/score_perfect.txt"
echo "== trees, heard (all voices and speeds)";              "$nlbtc" score "$out/heard_score.tsv" > "$out/score_heard.txt" || true; head -1 "$out/score_heard.txt"
for voice in $voices; do
  name=${voice//+/_}; name=${name//:/_}
  echo "== trees, heard ($voice)"; "$nlbtc" score "$out/heard_$name.tsv" > "$out/score_$name.txt" || true; head -1 "$out/score_$name.txt"
done
