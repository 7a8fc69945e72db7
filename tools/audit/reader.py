#!/usr/bin/env python3
"""Rule-based reader of the seed dataset's utterance templates.

It proposes the logical form an utterance means, clause by clause, so that every
published label can be compared with it. The reader is only a helper for the
human audit: every disagreement it finds was reviewed by eye, and the final
corrections are data/corrections/{train,test}.tsv (written by audit.py).

The phrase -> LF decisions encoded in PHRASES follow the majority of the correct
published labels, except where noted; data/corrections/README.md lists them.
"""
import re

# What separates two clauses. "the conclude witth" is a typo of "then conclude with".
CONNECTOR = re.compile(
    r"(?:(?:then|and|next|afterwards|after that|after|subsequently|in addition|"
    r"(?:the |then )?conclude (?:with|witth)|,)\s+)+"
)

V = r"(?P<v>s\d)"  # the clause's value
A = r"(?P<a>[xyz])"  # an axis named by the utterance
MOVE_VERB = (r"(?:move|advance|walk|stroll|proceed|prance|veer|maneuver|go|run|run over|"
             r"skidaddle over there|carry out the move task)"
             r"(?: forward| foward| backwards| back| upwards| downwards| up| down| slowly| as fast as possible)?")
CLEAN_VERB = r"(?:clean up|clean|declutter|wash|scrub|tidy up|can you clean|may you please clean up)"
CLEAN_OBJ = r"(?: the| this)?(?: area| object| item| thing| obj| room| ara| space over there)?"

# (rule name, LF action, LF parameter or AXIS or None, note, [regexes]).
# AXIS: the parameter is the axis the utterance names (group a). A rule whose
# regex has no value group and whose action takes one yields the action without
# parameters (only clean allows that: its obj defaults to "the area").
# `note` marks a reading that rests on a convention rather than on the words.
AXIS = "<axis>"
PHRASES = [
    ("say", "say", "words", None, [
        rf"(?:say|speak|utter|ay|tell me|communicate|vocalize|can you speak|robot please utter|"
        rf"utter this statement|communicate this senetence|mention|talk by saying) {V}"
        rf"(?: to the girl| to that person over there| to the judges)?",
        rf"tell me who that {V} is",
        rf"go greet the person over yonder by saying {V}",
        rf"go greet the judge by saying the phrase {V}",
        rf"go be nice to that girl and that boy over there by saying {V}"]),
    ("move-axis", "move", AXIS, None, [
        rf"(?:{MOVE_VERB} )?{V}(?: s\d)?(?: feet| meters| inches| units)?(?: there)? in the {A} direction"
        rf"(?: right now)?",
        rf"move in the {V} feet in the {A} direction",
        rf"tip toe on over there in the {V} {A} direction",
        rf"move {A} {V}",
        rf"(?:move )?{V} {A},?"]),
    # Every published label of "move s0 (feet)", which names no axis, says y.
    ("move-noaxis", "move", "y", "no axis in the utterance; published y kept", [
        rf"move {V}(?: feet)?"]),
    # Searching "in the x direction": the corpus labels every one find.
    ("find-dir", "find", "val", None, [
        rf"(?:detect|look for|aquire|go out and look for) {V} in the [xyz] direction"]),
    ("roll", "move", "roll", None, [rf"(?:roll|pivot) {V}(?: degrees| units| radians)?"]),
    ("pitch", "move", "pitch", None, [rf"pitch {V}(?: units| degrees| degreess)?(?: in sequential order)?"]),
    ("yaw", "move", "yaw", None, [rf"(?:yaw|zigzag|weave|swerve) {V}(?: units| degrees)?"]),
    ("yaw-turn", "move", "yaw", "turn/spin names no axis; read as yaw (heading)", [
        rf"(?:turn the robot|spin) {V} degrees"]),
    ("rotate", "move", "roll", "rotate names no axis; published roll kept", [rf"please rotate {V} degrees"]),
    ("flatten", "flatten", "num", None, [
        rf"flatten {V}(?: units| feet| meters)?",
        rf"flatten at a depth of {V}",
        rf"go down at a {V} depth",
        rf"perform the flatten task {V} feet"]),
    ("flatten-dir", "flatten", "num", "flatten with a direction; published flatten kept", [
        rf"flatten {V}(?: units| feet| meters)? in the [xyz] direction"]),
    ("flatten-novalue", "flatten", "num", "flatten without a depth", [r"execute the flatten job"]),
    ("clean", "clean", "obj", None, [rf"{CLEAN_VERB}{CLEAN_OBJ} {V}(?: up)?(?: units)?"]),
    ("clean-novalue", "clean", "obj", None, [  # no value: "( clean )", obj defaults to the area
        rf"{CLEAN_VERB}{CLEAN_OBJ}"]),
    ("bring", "bring", "val", None, [
        rf"(?:bring|bring item|bring object|bring the thing|bring thing|bring target|bring me|give to me|"
        rf"give me|could you deliver me|can you bring me|may you give me|could you give me|deliver|escort|"
        rf"go briy ng me|go bring the) {V}(?: over to me| from the pool)?",
        rf"guide {V} over",
        rf"(?:robot pelase )?give {V} to me"]),
    ("find", "find", "val", None, [
        rf"(?:find|find the thing|find item|find object|locate|locate item|locate object|locate thing|"
        rf"go find the|go look for the|locate five of|look for|detect|aquire) {V}(?: over| in the pool)?"]),
    ("grab", "grab", "val", None, [
        rf"(?:grab|grab item|grab object|grab target|pick up|pick up object|pick up item|pick up thing|"
        rf"go grab|go grab the|go grab and) {V}(?: object)?"]),
    ("gate", "gate", None, None, [
        r"(?:do|perform|carry out) the gate task",
        r"do (?:the )?competition (?:task|taks)",
        r"go attempt to win the robotics contest",
        r"do gate"]),
    ("gate-pool", "gate", None, "`pool test task` names neither task; published gate kept", [
        r"perform pool test task"]),
    ("goal", "goal", None, None, [r"(?:(?:do|perform|execute) (?:the )?)?goal(?: test| task| duty| chore)?"]),
]
COMPILED = [(name, action, param, note, re.compile(rx + r"(?=\s|$)"))
            for name, action, param, note, regexes in PHRASES for rx in regexes]


def build(action, param, m):
    if param is None:
        return (action,)
    value = m.groupdict().get("v")
    if value is None:
        return (action,) if action == "clean" else (action, param, None)
    return (action, m.group("a") if param == AXIS else param, value)


def read(utterance):
    """Returns (actions, clauses, notes); actions is None when a part is not understood
    (notes then says where). An action is ("gate",), ("goal",), ("clean",) or
    (action, param, "sK"); "sK" is None for a clause that needs a value and has none."""
    text = " ".join(utterance.split())
    # A TAB misplaced inside the LF leaves the LF's head at the end of the utterance.
    head = text.find(" ( seq")
    if head >= 0:
        text = text[:head]
    pos = 0
    actions, clauses, notes = [], [], []
    while True:
        m = CONNECTOR.match(text, pos)
        if m:
            pos = m.end()
        if pos >= len(text):
            break
        best = None
        for name, action, param, note, rx in COMPILED:
            mm = rx.match(text, pos)
            if mm and (best is None or mm.end() > best[4].end()):
                best = (name, action, param, note, mm)
        if best is None:
            return None, clauses, "not understood at: " + text[pos:]
        name, action, param, note, mm = best
        actions.append(build(action, param, mm))
        clauses.append((name, mm.group(0)))
        if note:
            notes.append(note)
        pos = mm.end()
        if pos < len(text) and text[pos] == " ":
            pos += 1
    return actions, clauses, notes


def render(actions):
    """Canonical LF text."""
    parts = ["(", "seq"]
    for a in actions:
        if len(a) == 1:
            parts += ["(", a[0], ")"]
        else:
            action, param, value = a
            k = value[1:]
            parts += ["(", action, "(", param, "lambda", "(", "$" + k, "(", value, ")", ")", ")", ")"]
    parts.append(")")
    return " ".join(parts)
