#!/usr/bin/env python3
"""Audits the published seed labels against tools/audit/reader.py and writes the
corrections files.

    python3 tools/audit/audit.py [--seed DIR] [--out DIR] [--report FILE]

For every line: the reader's proposal is compared with the published LF. A line
whose label agrees (token for token, after whitespace is collapsed) gets no row.
Otherwise the row's corrected LF and reason come from, in this order:
  1. tools/audit/decisions.tsv (hand decisions: KEEP, DROP or an explicit LF),
  2. the reader's proposal, with a reason derived from the difference.
Every row written was reviewed by eye (see data/corrections/README.md); the
decisions file records the cases where the reader alone is not enough.
"""
import argparse
import difflib
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lf  # noqa: E402
import reader  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

SHIFT_TEMPLATE = re.compile(r"^flatten s0 (?:then|next|subsequently|afterwards) (?:roll|pivot) s1 ")


def describe(a):
    if len(a) == 1:
        return a[0] if a[0] != "clean" else "clean (no obj)"
    action, param, value = a
    if action == "move":
        return f"move {param} {value}"
    return f"{action} {value}"


def malformation(published):
    """A specific description of what is wrong with a published LF's form, or None."""
    problems = []
    raw = published.split()
    glued = [t for t in raw if len(t) > 1 and ("(" in t or ")" in t)]
    if glued:
        problems.append("malformed: " + ", ".join(f"`{t}`" for t in dict.fromkeys(glued)) + " not space separated")
    toks = lf.tokens(published)
    if toks[:2] != ["(", "seq"]:
        problems.append("malformed: TAB misplaced inside the LF, the loaded LF lacks its head `( seq ( ... lambda`"
                        " (left at the end of the utterance)")
        return problems
    if "goal" in toks and toks[toks.index("goal") - 1] != "(":
        problems.append("malformed: `goal` without its parentheses")
        return problems
    if toks.count("(") != toks.count(")"):
        problems.append(f"malformed: unbalanced parentheses ({toks.count('(')} open, {toks.count(')')} close)")
    try:
        lf.parse(published)
    except lf.LFError as e:
        msg = str(e)
        m = re.match(r"unknown action `(\w+)`", msg)
        if m and m.group(1) in ("obj", "words"):
            i = next(i for i in range(len(toks) - 3)
                     if toks[i] == m.group(1) and toks[i + 2] in lf.ACTIONS and toks[i + 3] == "lambda")
            problems.append(f"malformed: action and parameter swapped (`( {toks[i]} ( {toks[i + 2]} lambda` "
                            f"for `( {toks[i + 2]} ( {toks[i]} lambda`)")
        elif m:
            problems.append(f"off-schema action `{m.group(1)}`")
        elif "has no parameter" in msg:
            problems.append("off-schema: " + msg.replace("`", "'"))
        elif "found `lambda`" in msg:
            problems.append("malformed: parameter name missing before `lambda`")
        elif "expected `lambda`" in msg:
            problems.append("malformed: `lambda` missing")
        elif "bad value reference" in msg:
            problems.append("malformed: " + msg)
        elif not problems:
            problems.append("malformed: " + msg)
    return problems


def lenient_parse(published):
    """Best-effort reading of a malformed LF's actions, for describing the label's meaning."""
    toks = lf.tokens(published)
    acts = []
    i = 0
    while i < len(toks):
        t = toks[i]
        if t in ("gate", "goal"):
            acts.append((t,))
        elif t in lf.ACTIONS and lf.ACTIONS[t] is not None or t in ("obj", "words"):
            j = i + 1
            while j < len(toks) and toks[j] == "(":
                j += 1
            param = toks[j] if j < len(toks) else "?"
            m = re.search(r"\b(s\d)\b", " ".join(toks[i:i + 12]))
            value = m.group(1) if m else None
            if param == "lambda":
                param = {"bring": "val", "find": "val", "grab": "val"}.get(t, "?")
            if t in ("obj", "words"):  # `( obj ( clean ...`: action and parameter swapped
                t, param = param, t
            acts.append((t, param, value))
            i = j
        i += 1
    return acts


def semantic_difference(utterance, published_acts, proposed, clauses):
    """Reason text for a label whose meaning differs from the reading."""
    prefix = "actions shifted one slot (flatten/roll template)" if SHIFT_TEMPLATE.match(utterance) else None
    details = []
    sm = difflib.SequenceMatcher(a=[describe(a) for a in published_acts], b=[describe(a) for a in proposed],
                                 autojunk=False)
    for op, i1, i2, j1, j2 in sm.get_opcodes():
        if op == "equal":
            continue
        pub = published_acts[i1:i2]
        pro = proposed[j1:j2]
        said = clauses[j1:j2]
        n = min(len(pub), len(pro))
        for p, q, c in zip(pub[:n], pro[:n], said[:n]):
            details.append(pair_reason(p, q, c))
        if len(pub) > n:
            details.append("label has extra `" + ", ".join(describe(p) for p in pub[n:]) + "` the utterance lacks")
        if len(pro) > n:
            details.append("label lacks " + ", ".join(f"`{c}`" for c in said[n:]))
    body = "; ".join(d for d in details if d)
    return f"{prefix}: {body}" if prefix else body


def pair_reason(p, q, clause):
    if q == ("clean",) and len(p) == 3 and p[0] == "clean":
        return (f"`{clause}` gives no value: `( clean )` (obj defaults to the area), "
                f"label binds {p[2]}, which is not this clause's value")
    if len(p) == 3 and len(q) == 3 and p[0] == q[0] == "move" and p[2] == q[2]:
        if p[1] in "xyz" and q[1] in "xyz":
            return f"`{clause}`: utterance says {q[1]} axis, label says {p[1]}"
        return f"`{clause}` is move {q[1]}, label says move {p[1]}"
    if len(p) == 3 and len(q) == 3 and p[0] == q[0] and p[1] == q[1]:
        return f"`{clause}`: utterance has {q[2]}, label uses ${p[2][1:]} ( {p[2]} )"
    return f"`{clause}` is {describe(q)}, label says {describe(p)}"


def load_decisions(path):
    decisions = {}
    if not os.path.exists(path):
        return decisions
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            if not line.strip() or line.startswith("#"):
                continue
            fields = line.rstrip("\n").split("\t")
            if len(fields) != 4:
                raise SystemExit(f"{path}:{number}: expected FILE LINE DECISION REASON, found {len(fields)} fields")
            file, num, decision, why = fields
            decisions[(file, int(num))] = (decision, why)
    return decisions


HEADER = """# Corrections to the published seed labels ({name}_data.txt), applied by the data pipeline.
# Columns (TAB separated): LINE  PUBLISHED_LF  CORRECTED_LF  REASON
#   LINE          1-based line number in /work/shared/data/seed/{name}_data.txt
#   PUBLISHED_LF  the LF of that line exactly as the loader reads it (text after the TAB, or from the
#                 first " (" when the line has no TAB), whitespace runs collapsed to one space
#   CORRECTED_LF  what the utterance means, canonical spacing; DROP = utterance unrecoverable, line removed
#   REASON        why; human-reviewed. Method, phrase table and ambiguous cases: data/corrections/README.md
# Generated by tools/audit/audit.py from tools/audit/reader.py + tools/audit/decisions.tsv; do not hand-edit.
"""


def audit(name, path, decisions):
    rows, report, stats = [], [], {"lines": 0, "read": 0, "agree": 0}
    for number, utterance, published, had_tab in lf.load(path):
        stats["lines"] += 1
        proposed, clauses, notes = reader.read(utterance)
        if proposed is not None and any(len(a) == 3 and a[2] is None for a in proposed):
            notes = "a clause needs a value the utterance does not give"
            proposed = None
        if proposed is not None:
            stats["read"] += 1
        decision = decisions.get((name, number))
        problems = malformation(published)
        head = utterance.find(" ( seq")
        try:
            # A TAB misplaced inside the LF: judge the label the file meant (head + loaded part).
            published_acts = lf.parse(utterance[head + 1:] + " " + published if head >= 0 else published)
        except lf.LFError:
            published_acts = lenient_parse(published)
        canonical_ok = not problems
        agrees = proposed is not None and canonical_ok and published_acts == proposed
        if agrees:
            stats["agree"] += 1
        if decision:
            kind, why = decision
            if kind == "KEEP":
                report.append((number, "KEEP", utterance, published, why))
                continue
            corrected = "DROP" if kind == "DROP" else lf.canonical(kind)
            if corrected != "DROP":
                lf.parse(corrected)  # a hand-written LF must be well formed
            rows.append((number, published, corrected, why))
            report.append((number, "DECIDED", utterance, published, corrected + "  <- " + why))
            continue
        if agrees:
            if notes:
                report.append((number, "CONVENTION", utterance, published, "; ".join(notes)))
            continue
        if proposed is None:
            report.append((number, "UNREAD", utterance, published, notes))
            continue
        corrected = reader.render(proposed)
        reasons = list(problems)
        if published_acts != proposed:
            reasons.append(semantic_difference(utterance, published_acts, proposed, [c for _, c in clauses]))
        reasons += [f"reading: {note}" for note in notes]
        why = "; ".join(r for r in reasons if r)
        rows.append((number, published, corrected, why))
        report.append((number, "CORRECTED", utterance, published, corrected + "  <- " + why))
    return rows, report, stats


CATEGORIES = [  # (category, test on the reason text), in the order a row is counted under
    ("dropped", lambda why, corrected: corrected == "DROP"),
    ("shifted flatten/roll template", lambda why, c: why.startswith("actions shifted") or "; actions shifted" in why),
    ("off-schema action or parameter", lambda why, c: "off-schema" in why or "swapped" in why),
    ("malformed LF", lambda why, c: "malformed" in why),
    ("clean without a value bound to a placeholder", lambda why, c: "gives no value" in why),
    ("wrong axis or rotation", lambda why, c: "axis, label says" in why or re.search(r"is move \w+, label says move", why)),
    ("wrong placeholder", lambda why, c: "utterance has s" in why),
    ("missing or extra action", lambda why, c: "label lacks" in why or "label has extra" in why),
    ("`locate` labelled bring (read: find)", lambda why, c: re.search(r"`locate[^`]*` is find s\d, label says bring", why)),
    ("`go grab` labelled find (read: grab)", lambda why, c: re.search(r"`go grab[^`]*` is grab s\d, label says find", why)),
    ("wrong action", lambda why, c: ", label says" in why),
]


def category(why, corrected):
    for name, test in CATEGORIES:
        if test(why, corrected):
            return name
    return "other"


def check(rows, path):
    """The rows must apply the way src/dataset/dataset.cpp applies them."""
    loaded = {number: published for number, _, published, _ in lf.load(path)}
    numbers = [r[0] for r in rows]
    assert numbers == sorted(set(numbers)), "rows must be sorted and unique"
    for number, published, corrected, why in rows:
        assert loaded[number] == published, (number, published)
        assert why, number
        if corrected != "DROP":
            lf.parse(corrected)
            assert corrected == lf.canonical(corrected), number


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", default="/work/shared/data/seed")
    ap.add_argument("--out", default=os.path.join(REPO, "data", "corrections"))
    ap.add_argument("--report", default=None, help="write every reviewed case here")
    args = ap.parse_args()
    decisions = load_decisions(os.path.join(HERE, "decisions.tsv"))
    report_lines = []
    for name in ("train", "test"):
        rows, report, stats = audit(name, os.path.join(args.seed, f"{name}_data.txt"), decisions)
        check(rows, os.path.join(args.seed, f"{name}_data.txt"))
        with open(os.path.join(args.out, f"{name}.tsv"), "w", encoding="utf-8") as f:
            f.write(HEADER.format(name=name))
            for number, published, corrected, why in rows:
                for field in (published, corrected, why):
                    assert "\t" not in field and "\n" not in field
                f.write(f"{number}\t{published}\t{corrected}\t{why}\n")
        counts = {}
        for _, _, corrected, why in rows:
            counts[category(why, corrected)] = counts.get(category(why, corrected), 0) + 1
        print(f"{name}: {stats['lines']} lines, reader covers {stats['read']}, "
              f"reader agrees with the published label on {stats['agree']}, {len(rows)} correction rows, "
              f"{sum(1 for r in report if r[1] == 'UNREAD')} unread without a decision")
        for cat, _ in CATEGORIES + [("other", None)]:
            if cat in counts:
                print(f"  {counts[cat]:4d}  {cat}")
        for number, kind, utterance, published, what in report:
            report_lines.append(f"{name}:{number}\t{kind}\t{utterance}\n\tpublished: {published}\n\t{what}\n")
    if args.report:
        with open(args.report, "w", encoding="utf-8") as f:
            f.writelines(report_lines)


if __name__ == "__main__":
    main()
