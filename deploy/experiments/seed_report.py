#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The experiments' verdicts over seeds (deploy/experiment.sh).

  seed_report.py annotate SUMMARY RESOLVED RUNNER FRAMES
                                                    adds "seed", "control", "runner", "overrides"
                                                    (its --set changes) and "frames" to one run's
                                                    summary.json
  seed_report.py seeds ID DIR OUT                   DIR/S-on/ and DIR/S-off/summary.json of every
                                                    seed S -> OUT (seeds.json); prints a table;
                                                    exit 0 when the experiment holds and its
                                                    control fails in every seed, 1 when not, 2
                                                    when a run left no summary
  seed_report.py frozen-plan DIR                    for each DIR/S-on/summary.json with a
                                                    circulation episode that ends 30 s before the
                                                    run: "S STEP START,END RECOVERY" (the frozen-C
                                                    control of Exp. IV: learning off at STEP)
  seed_report.py report DIR OUT [README]            every DIR/ID/seeds.json -> OUT (report.md);
                                                    with README, also the block between its
                                                    <!-- seeds:begin --> and <!-- seeds:end -->
  seed_report.py robustness DIR OUT [README]        every DIR/ID/VARIANT/seeds.json and
                                                    variant.json (experiments/robustness.sh) ->
                                                    OUT (robustness.md); with README, also its
                                                    <!-- robustness:begin --> ... :end --> block

seeds.json: {"id", "n", "seeds", "frames", "overrides", "holds_count", "holds", "off_holds_count", "control_fails",
"signatures": [{"name", "threshold", "comparison", "values", "median", "holds_count",
"off_values", "off_median", "off_holds_count", "meaning"}]}. A seed holds when every signature
holds in it; the experiment holds when at least 80 % of its seeds do (4 of 5); the control fails
when no seed of it holds. values[i] and off_values[i] are of seeds[i]. With frozen-C runs
(DIR/frozen-plan.txt and DIR/S-frozen/, Exp. IV) also "frozen": {"seeds", "recovery_on",
"recovery_frozen", "fall_frozen", "telling", "telling_count", "recovers_count", "fails"}: det A's
recovery after the same episode with learning on and with C frozen from its start, per seed that
circulated; a seed tells when det A recovered with learning on; "fails" when it recovers with C
frozen in none of those (control_fails then also needs it). When the runs report numbers with no
threshold (hk-signatures' "measures", the snakes) also "measures": [{"name", "meaning", "values",
"median", "off_values", "off_median"}]. With babbling runs (DIR/S-replay/: each seed's learning-on
motors sent again with learning off, each motor shifted by j/m of the run; the snakes) every
signature and measure also has "replay_values" and "replay_median", the signatures
"replay_holds_count", and the report "replay_holds_count" (seeds holding whole): reported beside
the control, not counted in control_fails. Every run of a sweep must have the same signatures,
--set changes and length, each value a finite number (else exit 2). The report takes only sweeps
of a scenario as its file says (no --set, its frames) from the scenario's own folder.
"""
import glob
import json
import math
import os
import re
import statistics
import sys
import tomllib

HOLD_SHARE = 0.8


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"seed_report: {path}: {e}", file=sys.stderr)
        sys.exit(2)


def annotate(summary, resolved, runner, frames):
    s = load(summary)
    with open(resolved, "rb") as f:
        e = tomllib.load(f).get("experiment", {})
    s["seed"] = e.get("run-seed", -1)
    s["control"] = e.get("control", "on")
    s["runner"] = runner
    # What makes the run another than the scenario file's: its --set changes and its length.
    s["overrides"] = e.get("overrides", [])
    s["frames"] = int(frames)
    with open(summary + ".tmp", "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")
    os.replace(summary + ".tmp", summary)


def frozen_plan(folder):
    for path in sorted(glob.glob(os.path.join(folder, "*-on", "summary.json"))):
        seed = os.path.basename(os.path.dirname(path))[:-len("-on")]
        if not re.fullmatch(r"\d{1,9}", seed):
            continue
        usable = [e for e in load(path).get("episodes", []) if e["recovery_window"]]
        if usable:
            e = usable[0]
            print(f"{seed} {max(1, int(e['start_seq']))} {e['start_s']:.2f},{e['end_s']:.2f} "
                  f"{e['det_A_recovery']:.6g}")


def frozen_report(folder, threshold):
    """The frozen-C control's verdict from DIR/frozen-plan.txt (what experiment.sh ran) and the
    frozen runs' summaries. A seed tells only where det A recovered with learning on; the control
    fails when it recovers with C frozen in none of those."""
    plan_path = os.path.join(folder, "frozen-plan.txt")
    if not os.path.isfile(plan_path):
        return None
    plan = [line.split() for line in open(plan_path) if line.strip()]
    seeds, recovery_on, recovery_frozen, fall_frozen = [], [], [], []
    for seed, _, _, on in plan:
        summary = os.path.join(folder, f"{seed}-frozen", "summary.json")
        if not os.path.isfile(summary):
            print(f"seed_report: the frozen-C run of seed {seed} left no summary.json "
                  f"(see {folder}/{seed}-frozen.log)", file=sys.stderr)
            sys.exit(2)
        r = load(summary)
        seeds.append(int(seed))
        recovery_on.append(float(on))
        recovery_frozen.append(value_of(r, "det_A_recovery_after_circulation"))
        fall_frozen.append(value_of(r, "det_A_fall_in_circulation"))
    telling = [on > threshold for on in recovery_on]
    recovers = sum(t and f > threshold for t, f in zip(telling, recovery_frozen))
    return {"seeds": seeds, "recovery_on": recovery_on, "recovery_frozen": recovery_frozen,
            "fall_frozen": fall_frozen, "telling": telling, "telling_count": sum(telling),
            "recovers_count": recovers, "fails": recovers == 0}


def value_of(summary, name):
    return next(g["value"] for g in summary["signatures"] if g["name"] == name)


def same_runs(eid, first, runs, overrides=True):
    """Every run has the first's signatures and measures, in order, each with a number, and (with
    `overrides`) the same --set changes and length: one experiment, not a mix."""
    def names(r, key):
        return [g.get("name") for g in r.get(key, [])]
    for r in runs:
        numbers = all(isinstance(g.get("value"), (int, float)) and not isinstance(g["value"], bool)
                      and math.isfinite(g["value"])
                      for key in ("signatures", "measures") for g in r.get(key, []))
        if (names(r, "signatures") != names(first, "signatures")
                or names(r, "measures") != names(first, "measures") or not numbers
                or (overrides and (r.get("overrides", []) != first.get("overrides", [])
                                   or r.get("frames") != first.get("frames")))):
            print(f"seed_report: {eid}: the runs are not of one experiment (their signatures, "
                  f"--set changes or lengths differ, or a value is not a finite number)",
                  file=sys.stderr)
            sys.exit(2)


def seeds(eid, folder, out):
    runs = {}
    for path in glob.glob(os.path.join(folder, "*-on")) + glob.glob(os.path.join(folder, "*-off")):
        m = re.fullmatch(r"(\d+)-(on|off)", os.path.basename(path))
        if m:
            runs.setdefault(int(m.group(1)), {})[m.group(2)] = path
    missing = [f"{s}-{c}" for s, r in sorted(runs.items()) for c in ("on", "off")
               if not os.path.isfile(os.path.join(r.get(c, "/nonexistent"), "summary.json"))]
    if not runs or missing:
        print(f"seed_report: {eid}: no summary.json for {', '.join(missing) or 'any seed'} "
              f"(see {folder}/*.log)", file=sys.stderr)
        sys.exit(2)
    order = sorted(runs)
    on = [load(os.path.join(runs[s]["on"], "summary.json")) for s in order]
    off = [load(os.path.join(runs[s]["off"], "summary.json")) for s in order]
    n = len(order)
    same_runs(eid, on[0], on + off)
    signatures = []
    for i, g in enumerate(on[0]["signatures"]):
        values = [r["signatures"][i]["value"] for r in on]
        off_values = [r["signatures"][i]["value"] for r in off]
        signatures.append({
            "name": g["name"], "threshold": g["threshold"], "comparison": g["comparison"],
            "meaning": g.get("meaning", ""),
            "values": values, "median": statistics.median(values),
            "holds_count": sum(r["signatures"][i]["holds"] for r in on),
            "off_values": off_values, "off_median": statistics.median(off_values),
            "off_holds_count": sum(r["signatures"][i]["holds"] for r in off)})
    holds_count = sum(r["holds"] for r in on)
    off_holds_count = sum(r["holds"] for r in off)
    report = {"id": eid, "n": n, "seeds": order, "frames": on[0].get("frames", 0),
              "overrides": on[0].get("overrides", []), "holds_count": holds_count,
              "holds": holds_count >= math.ceil(HOLD_SHARE * n),
              "off_holds_count": off_holds_count, "control_fails": off_holds_count == 0,
              "signatures": signatures}
    # Numbers reported with no threshold (hk-signatures' "measures"): their distributions only.
    measures = []
    for i, g in enumerate(on[0].get("measures", [])):
        values = [r["measures"][i]["value"] for r in on]
        off_values = [r["measures"][i]["value"] for r in off]
        measures.append({"name": g["name"], "meaning": g.get("meaning", ""),
                         "values": values, "median": statistics.median(values),
                         "off_values": off_values, "off_median": statistics.median(off_values)})
    if measures:
        report["measures"] = measures
    replay_dirs = [os.path.join(folder, f"{s}-replay", "summary.json") for s in order]
    if any(os.path.isfile(p) for p in replay_dirs):
        missing = [p for p in replay_dirs if not os.path.isfile(p)]
        if missing:
            print(f"seed_report: {eid}: no babbling summary {missing[0]} (see its .log)",
                  file=sys.stderr)
            sys.exit(2)
        replay = [load(p) for p in replay_dirs]
        same_runs(eid, on[0], replay, overrides=False)
        for i, g in enumerate(signatures):
            g["replay_values"] = [r["signatures"][i]["value"] for r in replay]
            g["replay_median"] = statistics.median(g["replay_values"])
            g["replay_holds_count"] = sum(r["signatures"][i]["holds"] for r in replay)
        for i, g in enumerate(measures):
            g["replay_values"] = [r["measures"][i]["value"] for r in replay]
            g["replay_median"] = statistics.median(g["replay_values"])
        report["replay_holds_count"] = sum(r["holds"] for r in replay)
    recovery = [g for g in on[0]["signatures"] if g["name"] == "det_A_recovery_after_circulation"]
    frozen = frozen_report(folder, recovery[0]["threshold"] if recovery else 2.0)
    if frozen:
        report["frozen"] = frozen
        report["control_fails"] = report["control_fails"] and frozen["fails"]
    with open(out + ".tmp", "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
    os.replace(out + ".tmp", out)
    print(f"{eid}: holds in {holds_count} of {n} seeds, learning off in {off_holds_count}")
    for g in signatures:
        print(f"  {g['name']:30s} {g['comparison'].replace('value ', ''):>14s} {g['threshold']:<8.4g}"
              f" on: median {g['median']:<10.4g} ({g['holds_count']}/{n})"
              f"  off: median {g['off_median']:<10.4g} ({g['off_holds_count']}/{n})")
    for g in measures:
        print(f"  {g['name']:30s} {'reported':>23s} on: median {g['median']:<10.4g}"
              f"        off: median {g['off_median']:<10.4g}")
    if "replay_holds_count" in report:
        print(f"  babbling (learnt motors replayed, shifted): holds in "
              f"{report['replay_holds_count']} of {n}; "
              + ", ".join(f"{g['name']} {g['replay_holds_count']}/{n}" for g in signatures))
    if frozen:
        print(f"  frozen C from an episode's start, seeds {frozen['seeds']}: det A recovery "
              f"{[round(v, 3) for v in frozen['recovery_frozen']]} (learning on: "
              f"{[round(v, 3) for v in frozen['recovery_on']]}); of the {frozen['telling_count']} "
              f"that recover with learning on, {frozen['recovers_count']} recover with C frozen")
    print(f"{eid}: {'holds' if report['holds'] else 'DOES NOT HOLD'} over seeds; control "
          f"{'fails in every seed' if report['control_fails'] else 'HOLDS IN SOME SEED'}; {out}")
    sys.exit(0 if report["holds"] and report["control_fails"] else 1)


NAME_TEXT = re.compile(r"[A-Za-z0-9_]{1,64}")
COMPARISONS = ("value > threshold", "value < threshold")


def well_formed(r):
    """A seeds.json whose every field the report writes is what seeds() writes: whole numbers,
    finite numbers, names, one of two comparisons. Nothing else reaches README.md."""
    def count(v):
        return isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 10**9

    def number(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

    def numbers(v, n):
        return isinstance(v, list) and len(v) == n and all(number(e) for e in v)

    if not isinstance(r, dict) or not count(r.get("n")) or r["n"] < 1:
        return False
    n = r["n"]
    if not (isinstance(r.get("seeds"), list) and len(r["seeds"]) == n
            and all(count(v) for v in r["seeds"])
            and all(count(r.get(k)) for k in ("holds_count", "off_holds_count"))
            and isinstance(r.get("holds"), bool) and isinstance(r.get("control_fails"), bool)
            and isinstance(r.get("signatures"), list) and isinstance(r.get("measures", []), list)):
        return False
    babbling = "replay_holds_count" in r
    if babbling and not count(r["replay_holds_count"]):
        return False
    for g in r["signatures"] + r.get("measures", []):
        is_signature = "threshold" in g if isinstance(g, dict) else False
        if not (isinstance(g, dict) and isinstance(g.get("name"), str)
                and NAME_TEXT.fullmatch(g["name"]) and numbers(g.get("values"), n)
                and numbers(g.get("off_values"), n)
                and (not babbling or numbers(g.get("replay_values"), n))):
            return False
        if is_signature and not (number(g["threshold"]) and g.get("comparison") in COMPARISONS
                                 and count(g.get("holds_count")) and count(g.get("off_holds_count"))
                                 and (not babbling or count(g.get("replay_holds_count")))):
            return False
    if r["signatures"] and not all("threshold" in g for g in r["signatures"]):
        return False
    z = r.get("frozen")
    if z is not None and not (isinstance(z, dict) and isinstance(z.get("seeds"), list)
                              and all(count(v) for v in z["seeds"])
                              and numbers(z.get("recovery_frozen"), len(z["seeds"]))
                              and numbers(z.get("recovery_on"), len(z["seeds"]))
                              and count(z.get("telling_count")) and count(z.get("recovers_count"))):
        return False
    return True


def spread(values):
    return f"{statistics.median(values):.3g} [{min(values):.3g}, {max(values):.3g}]"


def report(folder, out, readme=None):
    lines = ["# Experiments over seeds", "",
             "Generated by `deploy/experiment.sh --all` (deploy/experiments/seed_report.py). Each "
             "experiment runs in process for every seed, with controller learning on and off "
             "(the control); a seed holds when every signature holds; an experiment holds when "
             f"{HOLD_SHARE:.0%} of its seeds do. Values: median [min, max] over seeds.", "",
             "| experiment | seeds | holds (on) | holds (off) | verdict |", "|---|---|---|---|---|"]
    detail = []
    scenarios = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios")
    for path in sorted(glob.glob(os.path.join(folder, "*", "seeds.json"))):
        r = load(path)
        if not well_formed(r):
            print(f"seed_report: {path} is not a seeds.json this script wrote", file=sys.stderr)
            sys.exit(2)
        # Only a sweep of a scenario as its file says, in the scenario's own folder: a sweep with
        # --set changes, another length or another --out is not the experiment's.
        eid = os.path.basename(os.path.dirname(path))
        scenario = os.path.join(scenarios, f"{eid}.toml")
        if (r.get("id") != eid or not re.fullmatch(r"[A-Za-z0-9_-]{1,31}", eid)
                or not os.path.isfile(scenario) or r.get("overrides", []) != []
                or r.get("frames") != tomllib.load(open(scenario, "rb")).get("experiment", {}).get("frames")):
            print(f"report: {path} left out: not a sweep of scenario {eid!r} as its file says "
                  f"(--set {r.get('overrides')}, frames {r.get('frames')})", file=sys.stderr)
            continue
        verdict = "holds, control fails" if r["holds"] and r["control_fails"] else (
            "holds, but the control holds too" if r["holds"] else "does not hold")
        lines.append(f"| {r['id']} | {r['n']} | {r['holds_count']}/{r['n']} | "
                     f"{r['off_holds_count']}/{r['n']} | {verdict} |")
        babbling = "replay_holds_count" in r
        detail += ["", f"## {r['id']}", "", f"Seeds {r['seeds'][0]} to {r['seeds'][-1]}.", ""]
        if babbling:
            detail += [f"Babbling: each seed's learnt motors sent again with learning off, motor j "
                       f"shifted by j/m of the run (each motor's amplitude and spectrum, no "
                       f"coordination); it holds whole in {r['replay_holds_count']}/{r['n']} "
                       f"(activity_emerges fails by construction: the replay starts strong).", "",
                       "| signature | holds when | on | off | babbling |", "|---|---|---|---|---|"]
        else:
            detail += ["| signature | holds when | on | off |", "|---|---|---|---|"]
        for g in r["signatures"]:
            detail.append(f"| {g['name']} | {g['comparison'].replace('threshold', format(g['threshold'], '.4g'))} "
                          f"| {spread(g['values'])} ({g['holds_count']}/{r['n']}) "
                          f"| {spread(g['off_values'])} ({g['off_holds_count']}/{r['n']}) |"
                          + (f" {spread(g['replay_values'])} ({g['replay_holds_count']}/{r['n']}) |"
                             if babbling else ""))
        for g in r.get("measures", []):
            detail.append(f"| {g['name']} | reported, no threshold | {spread(g['values'])} "
                          f"| {spread(g['off_values'])} |"
                          + (f" {spread(g['replay_values'])} |" if babbling else ""))
        if "frozen" in r:
            z = r["frozen"]
            detail += ["", f"Frozen-C control (controller learning off from the start of a "
                       f"circulation episode), seeds {', '.join(map(str, z['seeds']))}: det A's "
                       f"recovery after the episode {', '.join(f'{v:.3g}' for v in z['recovery_frozen'])} "
                       f"(learning on: {', '.join(f'{v:.3g}' for v in z['recovery_on'])}); of the "
                       f"{z['telling_count']} seeds where it recovers with learning on, it recovers "
                       f"with C frozen in {z['recovers_count']}."]
    with open(out, "w") as f:
        f.write("\n".join(lines + detail) + "\n")
    print(f"report: {out}")
    if readme:
        replace_block(readme, "seeds", lines[4:] + [l.replace("## ", "#### ") for l in detail])


def replace_block(readme, name, lines):
    """Replaces the text between README's <!-- NAME:begin --> and <!-- NAME:end -->."""
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    text = open(readme).read()
    if begin not in text or end not in text:
        print(f"seed_report: {readme} has no {begin} ... {end} block", file=sys.stderr)
        sys.exit(2)
    head, rest = text.split(begin, 1)
    text = head + begin + "\n" + "\n".join(lines) + "\n" + end + rest.split(end, 1)[1]
    with open(readme + ".tmp", "w") as f:
        f.write(text)
    os.replace(readme + ".tmp", readme)
    print(f"report: the {name} block in {readme}")


def robustness(folder, out, readme=None):
    """One row per experiment and variant: how many seeds hold, and each signature's count."""
    rows = {}
    for path in glob.glob(os.path.join(folder, "*", "*", "seeds.json")):
        variant_path = os.path.join(os.path.dirname(path), "variant.json")
        if os.path.exists(variant_path):
            r, v = load(path), load(variant_path)
            rows.setdefault(r["id"], []).append((v["order"], v, r))
    lines = ["| experiment | variant | holds (on) | holds (off) | signatures holding (on) |",
             "|---|---|---|---|---|"]
    for eid in sorted(rows):
        for _, v, r in sorted(rows[eid], key=lambda row: row[0]):
            counts = ", ".join(f"{g['name']} {g['holds_count']}" for g in r["signatures"])
            lines.append(f"| {eid} | {v['description']} | {r['holds_count']}/{r['n']} | "
                         f"{r['off_holds_count']}/{r['n']} | {counts} |")
    if not rows:
        print(f"seed_report: no variants under {folder}", file=sys.stderr)
        sys.exit(2)
    seeds = sorted({tuple(r["seeds"]) for eid in rows for _, _, r in rows[eid]})
    note = (f"Seeds {', '.join(f'{s[0]} to {s[-1]}' for s in seeds)}; one choice moved at a "
            "time (deploy/experiments/robustness.sh). A seed holds when every signature holds "
            "in it; the counts after each name are seeds.")
    with open(out, "w") as f:
        f.write("\n".join(["# Robustness of the experiments", "", note, ""] + lines) + "\n")
    print(f"report: {out}")
    if readme:
        replace_block(readme, "robustness", [note, ""] + lines)


def main():
    if len(sys.argv) == 6 and sys.argv[1] == "annotate":
        annotate(*sys.argv[2:])
    elif len(sys.argv) == 5 and sys.argv[1] == "seeds":
        seeds(*sys.argv[2:])
    elif len(sys.argv) == 3 and sys.argv[1] == "frozen-plan":
        frozen_plan(sys.argv[2])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "report":
        report(*sys.argv[2:])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "robustness":
        robustness(*sys.argv[2:])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
