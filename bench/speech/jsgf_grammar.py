#!/usr/bin/env python3
"""A JSGF grammar of the robot's language, from the same sources as `nlbtc speech-model` (the corpora with their
placeholders, data/speech/phrases.txt and values.txt), to compare a grammar with the n-gram model (issue 13:
"measure which is better"). Bench only: bench/speech/README.md has the measured comparison.

  bench/speech/jsgf_grammar.py DICT > robot.jsgf      DICT: the pronunciations (model/robot.dic); a corpus
                                                      utterance with a word it lacks is left out, as speech-model does
"""
import re
import sys

SMALL = "zero one two three four five six seven eight nine".split()
TEENS = "ten eleven twelve thirteen fourteen fifteen sixteen seventeen eighteen nineteen".split()
TENS = "twenty thirty forty fifty sixty seventy eighty ninety".split()


def rule(name):
    return "<" + name.lower() + ">"


def words_of(pattern):
    out = []
    for w in pattern.split():
        out.append(rule(w[1:]) if w.startswith("$") else w)
    return " ".join(out)


def placeholder_class(lf, placeholder):
    tokens = lf.split()
    for i, t in enumerate(tokens):
        if t != placeholder:
            continue
        j = i
        while j > 0 and tokens[j] != "lambda":
            j -= 1
        action = tokens[j - 3] if j >= 3 else ""
        if action == "say":
            return "$MESSAGE"
        if action in ("find", "grab", "bring", "clean"):
            return "$OBJECT"
        return "$NUMBER"
    return "$OBJECT"


def main():
    known = set()
    for line in open(sys.argv[1]):
        if line.strip():
            known.add(line.split()[0].split("(")[0])
    alternatives = []
    for path in ("data/seed/train_data.txt", "data/generated/train.tsv"):
        for line in open(path):
            if not line.strip() or line.startswith("#") or "\t" not in line:
                continue
            text, lf = line.rstrip("\n").split("\t", 1)
            pattern = []
            for w in re.sub(r"[^a-z0-9'.]+", " ", text.lower()).split():
                if re.fullmatch(r"s\d+", w):
                    pattern.append(placeholder_class(lf, w))
                elif re.fullmatch(r"r\d+", w):
                    pattern.append("$ROUTINE")
                elif re.fullmatch(r"[0-9.]+", w):
                    pattern.append("$NUMBER")
                else:
                    pattern.append(w)
            if pattern and all(w.startswith("$") or w in known for w in pattern):
                alternatives.append(" ".join(pattern))
    for line in open("data/speech/phrases.txt"):
        if line.strip() and not line.startswith("#"):
            alternatives.append(line.strip())
    classes = {}
    for line in open("data/speech/values.txt"):
        if ":" in line and not line.startswith("#") and line.split(":")[0].isupper():
            name, values = line.split(":", 1)
            classes[name.strip()] = [v.strip() for v in values.split("|") if v.strip()]
    print("#JSGF V1.0;\ngrammar robot;\n")
    unique = sorted(set(alternatives))
    print("public <command> = " + "\n  | ".join("( " + words_of(a) + " )" for a in unique) + ";\n")
    for name, values in sorted(classes.items()):
        print(rule(name) + " = " + " | ".join("( " + words_of(v) + " )" for v in sorted(set(values))) + ";")
    small = " | ".join(SMALL[1:])
    print(f"<digit> = {small};")
    print(f"<teen> = {' | '.join(TEENS)};")
    print(f"<tens> = {' | '.join(TENS)};")
    print("<below_hundred> = <digit> | <teen> | <tens> [<digit>];")
    print("<whole> = zero | <below_hundred> | [a | one | <digit>] hundred [<below_hundred>];")
    print(f"<number> = [minus | negative] <whole> [point ( zero | {small} )];")


main()
