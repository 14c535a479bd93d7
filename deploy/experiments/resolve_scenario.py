#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""A scenario file made concrete for one run: the file deploy/experiment.sh hands to the daemons
(--config), to hk-param (its [[schedule]]) and to hk-experiment (--scenario), so that the
distributed and the in-process run read the very same settings.

  resolve_scenario.py SCENARIO OUT [--seed S] [--control on|off] [--freeze-at STEP]
                                    [--set NAME=VALUE ...]

--seed S      every seed of the run from one number: the plant's noise seed, the controller's
              seed, and the schedule's random draws ([experiment] random-c = [BASE, LAMBDA]: the
              step-0 C request becomes C_ij = BASE + LAMBDA u_ij, u_ij uniform in [0, 1], Exp. I;
              with random-c-entries = "diagonal" only C_ii gets the LAMBDA u_ii).
              Two values of S are two independent runs. Without it the file's own seeds and
              values are used.
--control off controller learning off from the start (learn-controller = 0) and every schedule
              entry that would switch it on dropped: the negative control of every experiment.
--freeze-at K controller learning switched off at step K (a schedule entry): the frozen-C
              control of Exp. IV, C held from the start of a circulation episode on.
--set N=V     a controller parameter for the whole run ([controller] N = V; schedule entries of N
              are dropped); plant.N=V and monitor.N=V set a key of those tables. The daemons and
              hk-experiment check N and V as they check any key of the file.
Also: [controller] state-every = 5 (an hk/state sample every 5 steps, what the signatures read)
unless the file sets it. Prints the number of schedule entries kept. Exit 1 on a bad file or
argument (2 on a malformed command line), with the reason.
The file is input like any other: only the tables above and [[schedule]], each table only the
keys of ALLOWED (the robot, its world, the learning, the analysis; never a daemon's path,
profile, domain or endpoint, so neither a file nor --set can make a daemon write elsewhere or
leave loopback), [experiment] signatures only the flags of SIGNATURE_FLAGS with whole numbers,
and values that are numbers or plain words (free text in [experiment] is printable ASCII).
"""
import argparse
import json
import math
import random
import re
import sys
import tomllib

NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,30}")
WORD = re.compile(r"[A-Za-z0-9_.+-]{0,64}")
TABLES = ("plant", "controller", "monitor")
# What a scenario (or --set) may say: the robot, its world, the controller's learning and the
# monitor's analysis. The daemons' paths, profiles, domains, endpoints and priorities are the
# script's: a scenario file is input like any other, and none of those may come from it.
ALLOWED = {
    "plant": {"robot", "sensors", "env", "step", "control-interval", "noise", "seed",
              "shell-damping", "basin-curvature", "segments", "snake-axes", "snake-torque"},
    "controller": {"eps-c", "eps-a", "damping", "reg", "clip-c", "clip-a", "noise", "c-init",
                   "a-init", "init-random", "seed", "learn-controller", "learn-model",
                   "state-every"},
    "monitor": {"sensor-window", "sensor-hop", "motor-window", "motor-hop", "channel-names",
                "max-hz", "basin-curvature", "rate"},
}
EXPERIMENT_KEYS = {"description", "frames", "signatures", "random-c", "random-c-entries",
                   "replay-control", "frozen-control"}
# hk-signatures' flags a scenario may hand it ([experiment] signatures), each with a whole number.
SIGNATURE_FLAGS = {"--switch-step"}


def refuse(message):
    sys.exit(f"resolve_scenario: {message}")


def value_text(key, v, free_text=False):
    if free_text and isinstance(v, str) and len(v) <= 200 and v.isprintable() and v.isascii():
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        if abs(v) > 2**63 - 1:
            refuse(f"{key}: {v} is out of range")
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            refuse(f"{key}: {v!r} is not a finite number")
        return repr(v)
    if isinstance(v, str) and WORD.fullmatch(v):
        return f'"{v}"'
    if isinstance(v, list) and all(isinstance(e, str) and WORD.fullmatch(e) for e in v):
        return "[" + ", ".join(f'"{e}"' for e in v) + "]"
    if isinstance(v, list) and all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in v):
        return "[" + ", ".join(value_text(key, e) for e in v) + "]"
    if free_text and isinstance(v, list):
        return "[" + ", ".join(value_text(key, e, True) for e in v) + "]"
    refuse(f"{key}: {v!r} is not a number, a flag or a plain word")


def allowed_key(where, table, key):
    if not isinstance(key, str) or not NAME.fullmatch(key) or key not in ALLOWED[table]:
        refuse(f"{where}: [{table}] {key!r} is not a key a scenario may set (the daemons' paths, "
               f"profiles and endpoints are the script's); it may set "
               f"{', '.join(sorted(ALLOWED[table]))}")


def random_c(draw, entries, size, rng, scenario):
    """C_ij = BASE + LAMBDA u_ij with u_ij uniform in [0, 1]: on every entry (the paper's words), or
    on the diagonal of a square C only (the authors' own simulator), where q^T C q = LAMBDA (u_00 +
    u_11) / 2 >= 0 for q = (1, -1) / sqrt 2."""
    if entries == "all":
        return [draw[0] + draw[1] * rng.random() for _ in range(size)]
    n = int(round(size ** 0.5))
    if n * n != size:
        refuse(f"{scenario}: random-c-entries = \"diagonal\" needs a square C, not {size} entries")
    return [draw[0] + (draw[1] * rng.random() if i % (n + 1) == 0 else 0.0) for i in range(size)]


def number(text):
    try:
        v = int(text) if re.fullmatch(r"[-+]?[0-9]+", text) else float(text)
    except ValueError:
        refuse(f"--set: '{text}' is not a number")
    if isinstance(v, float) and not math.isfinite(v):
        refuse(f"--set: '{text}' is not a finite number")
    return v


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scenario")
    p.add_argument("out")
    p.add_argument("--seed", type=int)
    p.add_argument("--control", choices=("on", "off"), default="on")
    p.add_argument("--freeze-at", type=int)
    p.add_argument("--set", action="append", default=[], dest="sets")
    a = p.parse_args()
    if a.freeze_at is not None and (a.freeze_at < 1 or a.control == "off"):
        refuse("--freeze-at needs a step of at least 1, and learning on")
    try:
        with open(a.scenario, "rb") as f:
            doc = tomllib.load(f)
    except (OSError, ValueError) as e:  # TOMLDecodeError is a ValueError, as is a 5000-digit int
        refuse(f"{a.scenario}: {e}")
    experiment = doc.get("experiment", {})
    if not isinstance(experiment, dict) or not all(isinstance(doc.get(t, {}), dict) for t in TABLES):
        refuse(f"{a.scenario}: [experiment], [plant], [controller] and [monitor] are tables")
    if not isinstance(doc.get("schedule", []), list) or not all(
            isinstance(e, dict) for e in doc.get("schedule", [])):
        refuse(f"{a.scenario}: [[schedule]] is a list of tables")
    frames = experiment.get("frames", 1)
    if isinstance(frames, bool) or not isinstance(frames, int) or not 1 <= frames <= 10**9:
        refuse(f"{a.scenario}: [experiment] frames is a whole number from 1 to 1e9, not {frames!r}")
    unknown = set(doc) - set(TABLES) - {"experiment", "schedule"}
    if unknown:
        refuse(f"{a.scenario}: no table {sorted(unknown)[0]!r} (experiment, plant, controller, "
               "monitor, schedule)")
    for k in experiment:
        if k not in EXPERIMENT_KEYS:
            refuse(f"{a.scenario}: [experiment] {k!r} is not a key of a scenario "
                   f"({', '.join(sorted(EXPERIMENT_KEYS))})")
    tables = {t: dict(doc.get(t, {})) for t in TABLES}
    for t in TABLES:
        for k in tables[t]:
            allowed_key(a.scenario, t, k)
    signatures = experiment.get("signatures", [])
    if (not isinstance(signatures, list) or len(signatures) % 2 != 0
            or not all(f in SIGNATURE_FLAGS and isinstance(v, str) and re.fullmatch(r"[0-9]{1,9}", v)
                       for f, v in zip(signatures[::2], signatures[1::2]))):
        refuse(f"{a.scenario}: [experiment] signatures is a list of flag and whole-number pairs, "
               f"the flags {', '.join(sorted(SIGNATURE_FLAGS))}")
    schedule = [dict(e) for e in doc.get("schedule", [])]
    for e in schedule:
        if not isinstance(e.get("name"), str) or not NAME.fullmatch(e["name"]):
            refuse(f"{a.scenario}: a [[schedule]] entry without a parameter name: {e!r}")
        step = e.get("step", 0)
        if isinstance(step, bool) or not isinstance(step, int) or not 0 <= step <= 10**12:
            refuse(f"{a.scenario}: a [[schedule]] entry's step is a whole number, not {step!r}")
    dropped = set()
    overrides = []
    for s in a.sets:
        name, _, text = s.partition("=")
        table, _, key = name.rpartition(".")
        table = table or "controller"
        if table not in TABLES or not NAME.fullmatch(key) or not text:
            refuse(f"--set needs [TABLE.]NAME=NUMBER (TABLE plant, controller or monitor), not '{s}'")
        key = key.replace("_", "-")
        allowed_key("--set", table, key)
        tables[table][key] = number(text)
        overrides.append(f"{table}.{key}={tables[table][key]!r}")
        if table == "controller":
            dropped.add(key.replace("-", "_"))
    if a.control == "off":
        tables["controller"]["learn-controller"] = 0
        dropped.add("learn_controller")
    schedule = [e for e in schedule if e["name"].replace("-", "_") not in dropped]
    if a.freeze_at is not None:
        schedule.append({"step": a.freeze_at, "name": "learn_controller", "value": 0})
        schedule.sort(key=lambda e: e.get("step", 0))
    tables["controller"].setdefault("state-every", 5)
    if a.seed is not None:
        rng = random.Random(a.seed)
        tables["plant"]["seed"] = rng.randrange(1, 2**31)
        tables["controller"]["seed"] = rng.randrange(1, 2**31)
        draw = experiment.get("random-c")
        if draw is not None:
            if (not isinstance(draw, list) or len(draw) != 2
                    or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                               and math.isfinite(v) for v in draw)):
                refuse(f"{a.scenario}: [experiment] random-c is [BASE, LAMBDA]")
            entries = experiment.get("random-c-entries", "all")
            if entries not in ("all", "diagonal"):
                refuse(f"{a.scenario}: [experiment] random-c-entries is \"all\" or \"diagonal\"")
            for e in schedule:
                if e["name"] == "C" and e.get("step", 0) == 0 and isinstance(e.get("value"), list):
                    e["value"] = random_c(draw, entries, len(e["value"]), rng, a.scenario)
    lines = ["# Resolved by deploy/experiments/resolve_scenario.py from " + a.scenario.split("/")[-1],
             f"# seed {a.seed if a.seed is not None else 'of the file'}, control {a.control}", ""]
    experiment["run-seed"] = a.seed if a.seed is not None else -1
    experiment["overrides"] = sorted(overrides)  # what --set changed: the run is not the file's
    experiment["control"] = a.control if a.freeze_at is None else "frozen"
    if a.freeze_at is not None:
        experiment["frozen-at-step"] = a.freeze_at
    lines.append("[experiment]")
    for k, v in experiment.items():
        lines.append(f"{k} = {value_text(k, v, free_text=True)}")
    for t in TABLES:
        lines += ["", f"[{t}]"] + [f"{k} = {value_text(k, v)}" for k, v in tables[t].items()]
    for e in schedule:
        lines += ["", "[[schedule]]"]
        if "step" in e:
            lines.append(f"step = {value_text('step', e['step'])}")
        lines.append(f'name = "{e["name"]}"')
        lines.append(f"value = {value_text('value', e.get('value'))}")
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(len(schedule))


if __name__ == "__main__":
    main()
