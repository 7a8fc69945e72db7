"""Reading the published files the way the C++ loader (src/dataset/dataset.cpp) does,
and parsing the robot LF language strictly."""
import re

ACTIONS = {  # action -> allowed parameter names; None = no parameters
    "move": {"x", "y", "z", "roll", "pitch", "yaw"},
    "flatten": {"num"},
    "say": {"words"},
    "clean": {"obj"},
    "bring": {"val"},
    "find": {"val"},
    "grab": {"val"},
    "goal": None,
    "gate": None,
}
# data/schema/robot.xml: clean's obj is optional (default "the area"), so "( clean )" is valid.
PARAMETER_OPTIONAL = {"clean"}


def squeeze(text):
    return " ".join(text.split())


def load(path):
    """[(line_number, utterance, published_lf, had_tab)] as the loader sees them:
    split at the first TAB, else before the first " (" ; whitespace collapsed.
    A TAB that stands after the LF has begun (the utterance part already holds
    " (") is misplaced: the line is split before its first " (" instead."""
    rows = []
    with open(path, "rb") as f:
        data = f.read().decode("utf-8")
    for number, line in enumerate(data.split("\n"), start=1):
        if line.endswith("\r"):
            line = line[:-1]
        if not squeeze(line):
            continue
        tab = line.find("\t")
        if tab >= 0 and " (" in line[:tab]:
            tab = -1
        if tab >= 0:
            rows.append((number, squeeze(line[:tab]), squeeze(line[tab + 1:]), True))
        else:
            paren = line.find(" (")
            rows.append((number, squeeze(line[:paren]), squeeze(line[paren + 1:]), False))
    return rows


def tokens(lf):
    return re.sub(r"([()])", r" \1 ", lf).split()


def canonical(lf):
    return " ".join(tokens(lf))


class LFError(Exception):
    pass


def parse(lf):
    """Strictly parses canonical-token LF into actions like reader.read returns.
    Raises LFError describing the first problem."""
    toks = tokens(lf)
    pos = 0

    def expect(tok):
        nonlocal pos
        if pos >= len(toks) or toks[pos] != tok:
            found = toks[pos] if pos < len(toks) else "end"
            raise LFError(f"expected `{tok}` at token {pos}, found `{found}`")
        pos += 1

    def take():
        nonlocal pos
        if pos >= len(toks):
            raise LFError("unexpected end")
        pos += 1
        return toks[pos - 1]

    expect("(")
    expect("seq")
    actions = []
    while pos < len(toks) and toks[pos] == "(":
        expect("(")
        name = take()
        if name not in ACTIONS:
            raise LFError(f"unknown action `{name}`")
        if ACTIONS[name] is None or (name in PARAMETER_OPTIONAL and pos < len(toks) and toks[pos] == ")"):
            expect(")")
            actions.append((name,))
            continue
        expect("(")
        param = take()
        if param not in ACTIONS[name]:
            raise LFError(f"action `{name}` has no parameter `{param}`")
        expect("lambda")
        expect("(")
        dollar = take()
        expect("(")
        value = take()
        if not re.fullmatch(r"\$\d", dollar) or not re.fullmatch(r"s\d", value) or dollar[1:] != value[1:]:
            raise LFError(f"bad value reference `{dollar} ( {value}`")
        expect(")")
        expect(")")
        expect(")")
        expect(")")
        actions.append((name, param, value))
    expect(")")
    if pos != len(toks):
        raise LFError(f"trailing tokens after the LF: `{' '.join(toks[pos:])}`")
    if not actions:
        raise LFError("empty seq")
    return actions
