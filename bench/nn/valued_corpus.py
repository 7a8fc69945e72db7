#!/usr/bin/env python3
"""The robot seed pairs with their placeholders replaced by values, for measuring the copy mechanism.

The seed corpus is anonymized (s0, s1, ... in both the utterance and the LF), so the model never
has to repeat a word it reads. Here every placeholder of a pair becomes one value in both sides:
a number (1-500) for numeric slots, a made-up word (two or three consonant-vowel syllables, so it
never collides with the corpus's own words) for `words`, `val` and `obj` slots, drawn from a
fixed pool with a seeded generator, so the output is the same on every run. The corrections of
data/corrections/train.tsv are applied first (as `nlbtc train --corrections` does), so
`--dev-split 0.1 --split-seed 1` picks the same pairs as on the robot corpus.

  bench/nn/valued_corpus.py [--seed N] SEED_TRAIN CORRECTIONS_TSV > OUT.txt

With --unseen-values DEV.txt, the last tenth of the pairs (in file order) go to DEV.txt instead, their
values drawn from pools the others never use (numbers 501-1000, other made-up words): a dev set for
`nlbtc train --dev DEV.txt` whose every value is one the model has never read, as a new robot's
names are.

With --compound-objects P, each `val` or `obj` value is, with probability P, two made-up words: said as two
words, written in the form as one token joined by "_" ("grab kesu lipo" -> "( grab ( val ... ( kesu_lipo ) ) )"),
as a robot's places and objects often are ("the charging station" -> "charging_station"). Drawn from a stream of
their own, so at P = 0 the corpus is byte for byte the one without the flag.

With --written, each utterance is written as a person types it: a capital first letter, a comma before half of
its "then"s, and a full stop at the end of four in five ("Say fugi, then find the thing kesu."), from a stream of
its own too.
"""
import argparse
import random
import re
import sys

NUMERIC = {"x", "y", "z", "roll", "pitch", "yaw", "num"}
SLOT = re.compile(r"\( (\w+) lambda \( \$\d+ \( (s\d+) \) \) \)")


def collapse(text):
    return " ".join(text.split())


def made_up_words(rng, count, taken):
    consonants, vowels = "bdfgklmnprstvz", "aeiou"
    words = []
    while len(words) < count:
        word = "".join(rng.choice(consonants) + rng.choice(vowels) for _ in range(rng.choice((2, 3))))
        if word not in taken:
            taken.add(word)
            words.append(word)
    return words


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--unseen-values", metavar="DEV", help="write the last tenth, with unseen values, here")
    parser.add_argument("--compound-objects", type=float, default=0.0, metavar="P",
                        help="share of object values that are two words, joined by _ in the form")
    parser.add_argument("--written", action="store_true",
                        help="capitals, commas and full stops as a person types them")
    parser.add_argument("train")
    parser.add_argument("corrections")
    args = parser.parse_args()

    corrections = {}
    with open(args.corrections, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            number, published, corrected = line.rstrip("\n").split("\t")[:3]
            corrections[int(number)] = (collapse(published), corrected)

    pairs = []
    with open(args.train, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            # Split at the TAB even where it stands inside the LF (4 lines; the
            # loader starts those LFs at the first " (" instead): every placeholder
            # still gets one value on both sides, only its slot kind may be
            # missed (then it is a number). Kept so, as the measured corpus was made.
            if "\t" in line:
                utterance, lf = line.split("\t", 1)
            else:  # as the loader reads it: the LF starts at the first " ("
                cut = line.index(" (")
                utterance, lf = line[:cut], line[cut + 1:]
            lf = collapse(lf)
            if number in corrections:
                published, corrected = corrections[number]
                if published != lf:
                    sys.exit(f"{args.train}:{number}: the correction's published LF is not this line's")
                if corrected == "DROP":
                    continue
                lf = corrected
            pairs.append((utterance.split(), lf.split()))

    rng = random.Random(args.seed)
    taken = {t for u, l in pairs for t in u + l}
    words = made_up_words(rng, 150, taken)   # for `words` (what to say)
    objects = made_up_words(rng, 100, taken)  # for `val` and `obj`
    # Drawn after the pools above, so the training side is the same with or without --unseen-values.
    unseen_rng = random.Random(args.seed + 1000)
    unseen_words = made_up_words(unseen_rng, 150, taken)
    unseen_objects = made_up_words(unseen_rng, 100, taken)
    compound_rng = random.Random(args.seed + 2000)
    written_rng = random.Random(args.seed + 3000)
    first_dev = len(pairs) - len(pairs) // 10 if args.unseen_values else len(pairs)
    dev = open(args.unseen_values, "w", encoding="utf-8") if args.unseen_values else None
    for index, (utterance, lf) in enumerate(pairs):
        unseen = index >= first_dev
        kinds = {name: kind for kind, name in SLOT.findall(" ".join(lf))}
        values = {}
        for token in utterance + lf:
            if re.fullmatch(r"s\d+", token) and token not in values:
                kind = kinds.get(token, "num")
                if kind in NUMERIC:
                    values[token] = str(rng.randint(501, 1000) if unseen else rng.randint(1, 500))
                else:
                    pool = (unseen_words if kind == "words" else unseen_objects) if unseen else (
                        words if kind == "words" else objects)
                    values[token] = rng.choice(pool)
                    if kind != "words" and args.compound_objects > 0 and \
                            compound_rng.random() < args.compound_objects:
                        values[token] += "_" + compound_rng.choice(pool)
        said = " ".join(values.get(t, t).replace("_", " ") for t in utterance)
        if args.written:
            said = "".join(", then" if part == " then" and written_rng.random() < 0.5 else part
                           for part in re.split(r"( then)(?= )", said))
            said = said[:1].upper() + said[1:] + ("." if written_rng.random() < 0.8 else "")
        line = said + "\t" + " ".join(values.get(t, t) for t in lf)
        print(line, file=dev if unseen else sys.stdout)
    if dev:
        dev.close()


if __name__ == "__main__":
    main()
