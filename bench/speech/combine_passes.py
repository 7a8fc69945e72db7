#!/usr/bin/env python3
"""Tree-level combination of decoding passes, offline (bench/speech/README.md, stop 22).

  bench/speech/combine_passes.py [--nlbtc build/nlbtc] [--all-trees] OUT1 [OUT2 ...] --thresholds 0.225 0.3

Each OUT is a run.sh out directory of the same recordings (one pass setting each, e.g. NLBTC_BENCH_ARGS="--warps
none --noise-floor 31"), its alternatives.tsv with the tree column. A pass's tree is chosen and made sure as
nlbtc::speech::choose_command does it (its first hypothesis that compiles, as sure as all its hypotheses compiling
to the same XML, at most 1); --all-trees gives every tree of a pass's N best its summed confidence instead. A
tree's combined confidence is the mean over the passes of its confidence in each (0 where a pass does not have
it); the tree of highest combined confidence is chosen (then the one its pass is surer of, then the earlier
pass's) and refused under the threshold. One OUT: the single pass as listen chooses. Trees are judged by
`nlbtc score` (a hypothesis is right when its tree is the expected one); printed per threshold: in-scope trees
right / refused / wrong, out-of-scope commands compiled (wrong too), and the WER of the words shown (the chosen
hypothesis's, else the first pass's best)."""
import argparse, collections, os, subprocess, tempfile


def load(out):
    rows = collections.defaultdict(list)
    with open(os.path.join(out, 'alternatives.tsv')) as f:
        for line in f:
            c = line.rstrip('\n').split('\t')
            rows[os.path.basename(c[0])].append(
                dict(k=int(c[1]), conf=float(c[2]), comp=c[3] == '1', cmd=c[4], words=c[5], tree=c[-1]))
    return rows


def references(out):
    refs = {}
    with open(os.path.join(out, 'list.tsv')) as f:
        for line in f:
            c = line.rstrip('\n').split('\t')
            refs[os.path.basename(c[0])] = (c[1], c[2:5])  # reference words, (category, FLU, FRD)
    return refs


def edit_distance(a, b):
    row = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        diagonal, row[0] = row[0], i
        for j in range(1, len(b) + 1):
            up = row[j]
            row[j] = min(row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1]))
            diagonal = up
    return row[len(b)]


def judge(nlbtc, passes, refs):
    """(recording, command) -> 'right' | 'wrong' | 'refused' for every hypothesis that compiles, by nlbtc score."""
    keys = sorted({(w, h['cmd']) for p in passes for w, hs in p.items() for h in hs if h['comp']})
    with tempfile.NamedTemporaryFile('w', suffix='.tsv', delete=False) as f:
        for w, command in keys:
            category, flu, frd = refs[w][1]
            f.write(f'{category}\t{command}\t{flu}\t{frd}\n')
        path = f.name
    report = subprocess.run([nlbtc, 'score', '--errors', path], capture_output=True, text=True).stdout.split('\n')
    os.unlink(path)
    verdict = {k: 'right' for k in keys}
    for i, line in enumerate(report):
        if line.startswith(path + ':'):
            n = int(line[len(path) + 1:].split(':')[0]) - 1
            verdict[keys[n]] = 'refused' if report[i + 2].strip() == 'got:  refused' else 'wrong'
    return verdict


def pass_trees(hypotheses, all_trees):
    """tree -> (confidence, its first hypothesis) in one pass."""
    first = next((h for h in hypotheses if h['comp']), None)
    if first is None:
        return {}
    trees = {}
    for h in hypotheses:
        if h['comp'] and h['k'] >= first['k']:
            c, shown = trees.get(h['tree'], (0.0, h))
            trees[h['tree']] = (c + h['conf'], shown)
    trees = {t: (min(c, 1.0), shown) for t, (c, shown) in trees.items()}
    return trees if all_trees else {first['tree']: trees[first['tree']]}


def choose(per_pass, all_trees, threshold):
    """-> (chosen hypothesis or None, words shown)"""
    trees = [pass_trees(hs, all_trees) for hs in per_pass]
    combined = collections.defaultdict(float)
    for p in trees:
        for t, (c, _) in p.items():
            combined[t] += c / len(per_pass)
    best = None
    for p in trees:
        for t, (c, h) in p.items():
            if best is None or (combined[t], c) > best[0]:
                best = ((combined[t], c), h)
    shown = per_pass[0][0]['words'] if per_pass[0] else ''
    if best is None or best[0][0] + 1e-12 < threshold:
        return None, shown
    return best[1], best[1]['words']


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('outs', nargs='+')
    parser.add_argument('--nlbtc', default='build/nlbtc')
    parser.add_argument('--all-trees', action='store_true')
    parser.add_argument('--thresholds', nargs='+', type=float, default=[0.3])
    args = parser.parse_args()
    passes = [load(out) for out in args.outs]
    refs = references(args.outs[0])
    verdict = judge(args.nlbtc, passes, refs)
    for threshold in args.thresholds:
        counts, errors, words = collections.Counter(), 0, 0
        for w, (reference, (_, flu, _)) in refs.items():
            h, shown = choose([p.get(w, []) for p in passes], args.all_trees, threshold)
            outcome = 'refused' if h is None else verdict[(w, h['cmd'])]
            counts[('out-of-scope ' if flu == 'REFUSE' else '') + outcome] += 1
            errors += edit_distance(reference.split(), shown.split())
            words += len(reference.split())
        print(f"threshold {threshold}: right {counts['right']} refused {counts['refused']} wrong {counts['wrong']}"
              f"  out-of-scope compiled {counts['out-of-scope wrong']}  WER {100.0 * errors / words:.2f}%")


if __name__ == '__main__':
    main()
