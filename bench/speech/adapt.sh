#!/bin/bash
# Adapts PocketSphinx's en-us acoustic model to the robot's commands: MAP re-estimation of its Gaussian means
# (sphinxtrain's bw and map_adapt) from the commands of an adaptation set, spoken, heard through nlbtc's own
# front end (silence topped up, noise floor, narrowed spread), and writes the adapted means (model/robot.means
# by default; `nlbtc listen` and `nlbtc serve` use the file beside the model where it exists).
#
# Usage: bench/speech/adapt.sh BUILD_DIR WORK_DIR [OUT_MEANS]   (paths from where it is run)
#
# By default the adaptation set is synthesized: data/eval/operator_commands_2.tsv (none of the commands that
# bench/speech/run.sh measures on) in 48 espeak-ng and flite voices at one speed each, 125-220 wpm
# (ADAPT_GROUPS), none of the voices any README figure holds out. The accents (Caribbean, West Midlands,
# Lancaster, New York) are each said in three to seven voice variants: with one or two each, the held-out voices
# of those accents gained less (bench/speech/README.md). A team adapts to its own voices instead with
# ADAPT_LISTS: one or more list.tsv files of their recordings (WAV<TAB>the words said, as bench/speech/run.sh
# writes them).
#
# Needs: sphinxtrain and pocketsphinx (Debian; bw, map_adapt, pocketsphinx_mdef_convert), espeak-ng, flite,
# sox (to synthesize), python3. Environment: ADAPT_TAU (the prior's weight in frames, default 500: chosen on
# voices held out and on recorded human speech, bench/speech/README.md), ADAPT_GROUPS ("VOICES:SPEED;..." ), ADAPT_LISTS.
set -euo pipefail
absolute() { case $1 in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
build=$(absolute "$1")
work=$(absolute "$2")
out_means=$(absolute "${3:-$(dirname "$0")/../../model/robot.means}")
tau=${ADAPT_TAU:-500}
default_groups="en-us+klatt2 en-us en-us+f3 en-gb-x-rp:140"
default_groups+=";en-us+klatt4 en-us+m3 en-us+f5 flite:slt:175"
default_groups+=";en-gb en-gb-scotland en-us+m1 en-us+f4:150"
default_groups+=";en-us+m5 en-us+klatt3 en-us+f1 en-us+m4:190"
default_groups+=";en-029+m3 en-gb-x-gbcwmd+f4 en-gb-x-gbclan+m5 en-us-nyc+f3:165"
default_groups+=";en-029+f5 en-gb-x-gbcwmd+m1 en-gb-x-gbclan+klatt2 en-us-nyc+m4:135"
default_groups+=";en-029+m1 en-gb-x-gbcwmd+klatt3 en-gb-scotland+f3 en-us+Andy:175"
default_groups+=";en-029+klatt4 en-gb-x-gbcwmd+m3 en-gb-x-rp+f1 en-us-nyc+m5:155"
default_groups+=";en-029+m5 en-gb-x-gbcwmd+f1 en-us+max en-gb+f5:125"
default_groups+=";en-029+klatt2 en-gb-x-gbcwmd+m4 en-us-nyc+klatt3 en-gb-scotland+m3:220"
default_groups+=";en-gb-x-gbclan+f1 en-us+Alex en-gb-x-rp+m4 en-029+f3:145"
default_groups+=";en-us-nyc+m1 en-gb-x-gbcwmd+f3 en-gb-scotland+klatt4 en-us+steph:200"
groups=${ADAPT_GROUPS:-$default_groups}
sphinxtrain=${SPHINXTRAIN_DIR:-/usr/lib/sphinxtrain}
model=${ADAPT_ACOUSTIC_MODEL:-/usr/share/pocketsphinx/model/en-us/en-us}
bench=$build/bench/speech/speech_bench
here=$(cd "$(dirname "$0")" && pwd)
given_lists=()
for list in ${ADAPT_LISTS:-}; do given_lists+=("$(absolute "$list")"); done
cd "$here/../.."  # the repository: data/, model/ (as run.sh)
for tool in "$sphinxtrain/bw" "$sphinxtrain/map_adapt" "$(command -v pocketsphinx_mdef_convert || echo pocketsphinx_mdef_convert)"; do
  [ -x "$tool" ] || { echo "adapt.sh: $tool is missing (Debian: apt-get install sphinxtrain pocketsphinx)" >&2; exit 2; }
done
[ -x "$bench" ] || { echo "adapt.sh: $bench is missing (build the project first)" >&2; exit 2; }
mkdir -p "$work"

# 1. The recordings, and their words.
lists=()
pids=()
if [ ${#given_lists[@]} -gt 0 ]; then
  lists=("${given_lists[@]}")
else
  n=0
  IFS=';' read -r -a group_list <<< "$groups"
  for group in "${group_list[@]}"; do
    n=$((n + 1))
    speed=${group##*:}
    voices=${group%:*}
    NLBTC_BENCH_SYNTHESIZE_ONLY=1 NLBTC_BENCH_COMMANDS=data/eval/operator_commands_2.tsv \
      NLBTC_BENCH_VOICES="$voices" NLBTC_BENCH_SPEEDS="$speed" "$here/run.sh" "$build" "$work/set$n" > "$work/set$n.log" &
    pids+=($!)
    lists+=("$work/set$n/list.tsv")
  done
  for pid in "${pids[@]}"; do wait "$pid"; done  # set -e: a failed synthesis stops the script
fi

# 2. Their cepstra as nlbtc's front end gives them to the decoder, from the unadapted model.
mkdir -p "$work/cepstra"
: > "$work/adapt.ctl"
: > "$work/adapt.lsn"
known=$work/known_words.txt
sed 's/[( ].*//' model/robot.dic | sort -u > "$known"
n=0
pids=()
for list in "${lists[@]}"; do  # side by side: each recording's cepstra depend on it alone
  n=$((n + 1))
  "$bench" --lm model/robot.lm --dict model/robot.dic --list "$list" --alternatives 1 --acoustic-means none \
    --cepstra-out "$work/cepstra" > "$work/cepstra$n.log" 2>&1 &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid"; done
for list in "${lists[@]}"; do
  # A recording whose words the dictionary lacks cannot be aligned: left out.
  awk -F'\t' -v dir="$work/cepstra" 'NR == FNR { known[$1] = 1; next }
    { n = split($2, w, " "); ok = n > 0; for (i = 1; i <= n; i++) if (!(w[i] in known)) ok = 0
      if (!ok) next
      base = $1; sub(/.*\//, "", base); sub(/\.[^.]*$/, "", base)
      print dir "/" base > ctl; print "<s> " $2 " </s> (" base ")" > lsn }' \
    ctl="$work/adapt.ctl.part" lsn="$work/adapt.lsn.part" "$known" "$list"
  cat "$work/adapt.ctl.part" >> "$work/adapt.ctl"
  cat "$work/adapt.lsn.part" >> "$work/adapt.lsn"
done
sed -i 's|^/||' "$work/adapt.ctl"  # bw joins -cepdir / and each line
echo "adapt.sh: $(wc -l < "$work/adapt.ctl") recordings"

# 3. The statistics of the model's Gaussians over them (Baum-Welch), then the MAP means.
hmm=$work/hmm
mkdir -p "$hmm" "$work/accum"
cp "$model"/* "$hmm/"
pocketsphinx_mdef_convert -text "$model/mdef" "$hmm/mdef.txt" > /dev/null 2>&1
python3 "$here/sendump_to_mixw.py" "$model/sendump" "$hmm/mixture_weights" > /dev/null
"$sphinxtrain/bw" -moddeffn "$hmm/mdef.txt" -ts2cbfn .ptm. -feat 1s_c_d_dd -svspec 0-12/13-25/26-38 -cmn batch \
  -agc none -varnorm no -dictfn model/robot.dic -fdictfn "$hmm/noisedict" -ctlfn "$work/adapt.ctl" \
  -lsnfn "$work/adapt.lsn" -cepdir / -cepext mfc -accumdir "$work/accum" -meanfn "$hmm/means" \
  -varfn "$hmm/variances" -mixwfn "$hmm/mixture_weights" -tmatfn "$hmm/transition_matrices" > "$work/bw.log" 2>&1
grep 'overall>' "$work/bw.log" | tail -1
"$sphinxtrain/map_adapt" -moddeffn "$hmm/mdef.txt" -ts2cbfn .ptm. -meanfn "$hmm/means" -varfn "$hmm/variances" \
  -mixwfn "$hmm/mixture_weights" -tmatfn "$hmm/transition_matrices" -accumdir "$work/accum" \
  -bayesmean no -fixedtau yes -tau "$tau" -mapmeanfn "$work/means" -mapvarfn "$work/variances.unused" \
  -mapmixwfn "$work/mixture_weights.unused" -maptmatfn "$work/transition_matrices.unused" > "$work/map_adapt.log" 2>&1
cp "$work/means" "$out_means.tmp" && mv "$out_means.tmp" "$out_means"
echo "adapt.sh: wrote $out_means (MAP means, tau $tau)"
