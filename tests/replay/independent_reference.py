#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Checks hk-replay against an independent NumPy implementation of the reference step.

The reference step of docs/design.md ("The reference step") is written out here a second time,
in NumPy with an explicit matrix inverse, and compared with hk-replay's output on random sensor
logs for several shapes and parameter sets (noise-free: hk-replay's noise comes from C++'s
mt19937_64, which NumPy does not reproduce). Usage: independent_reference.py HK_REPLAY
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np


def reference(xs, m, eps_c=0.1, eps_a=0.1, damping=0.0, reg=0.0, clip_c=0.0, clip_a=0.0,
              c_init=1.0, a_init=1.0, learn_controller=1, learn_model=1):
    n = xs.shape[1]
    C = c_init * np.eye(m, n)
    A = a_init * np.eye(n, m)
    h = np.zeros(m)
    b = np.zeros(n)
    x_prev = np.zeros(n)
    y_prev = np.zeros(m)

    def clip(d, bound):
        return np.clip(d, -bound, bound) if bound > 0 else d

    ys, es = [], []
    for t, x in enumerate(xs):
        E = 0.0
        if t > 0:
            xi = x - (A @ y_prev + b)
            gp = 1.0 - y_prev ** 2
            L = A @ np.diag(gp) @ C
            u = np.linalg.inv(L @ L.T + reg * np.eye(n)) @ xi
            v = L.T @ u
            E = float(xi @ u)
            mu = A.T @ u
            zeta = gp * mu
            rho = C @ v
            k = zeta * rho * y_prev
            dC = eps_c * (np.outer(zeta, v) - 2 * np.outer(k, x_prev))
            dh = -2 * eps_c * k
            dA = eps_a * np.outer(xi, y_prev) - damping * A
            db = eps_a * xi - damping * b
            if learn_controller:
                C = C + clip(dC, clip_c)
                h = h + clip(dh, clip_c)
            if learn_model:
                A = A + clip(dA, clip_a)
                b = b + clip(db, clip_a)
        y = np.tanh(C @ x + h)
        ys.append(y)
        es.append(E)
        x_prev, y_prev = x, y
    return np.array(ys), np.array(es), {"C": C, "h": h, "A": A, "b": b}


CASES = [
    (2, 2, {}),
    (3, 3, {"eps_c": 0.05, "eps_a": 0.2, "damping": 0.003}),
    (6, 3, {"reg": 0.01, "clip_c": 0.01, "clip_a": 0.05, "c_init": 0.5}),
    (4, 2, {"reg": 0.001, "learn_controller": 0, "a_init": 0.3}),
    (2, 3, {"reg": 0.0, "learn_model": 0, "c_init": 0.8}),
]


def main():
    replay = sys.argv[1]
    rng = np.random.default_rng(2006)
    failures = 0
    for n, m, params in CASES:
        steps = 300
        # A smooth, noisy signal like wheel velocities.
        t = np.arange(steps)[:, None]
        xs = 0.6 * np.sin(0.05 * t * (1 + np.arange(n))) + 0.05 * rng.standard_normal((steps, n))
        with tempfile.TemporaryDirectory() as tmp:
            state_path = os.path.join(tmp, "state.json")
            args = [replay, "--motors", str(m), "--state-out", state_path]
            for name, value in params.items():
                args += ["--" + name.replace("_", "-"), repr(value)]
            text = "\n".join(",".join(repr(float(v)) for v in row) for row in xs) + "\n"
            run = subprocess.run(args, input=text, capture_output=True, text=True, timeout=60)
            if run.returncode != 0:
                print(f"FAIL n={n} m={m} {params}: exit {run.returncode}: {run.stderr}")
                failures += 1
                continue
            lines = run.stdout.strip().split("\n")
            header = "step," + ",".join(f"y{i}" for i in range(m)) + ",E"
            got = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
            with open(state_path) as f:
                state = json.load(f)
        ys, es, final = reference(xs, m, **params)
        worst_y = np.max(np.abs(got[:, 1:1 + m] - ys))
        worst_e = np.max(np.abs(got[:, -1] - es) / np.maximum(1e-12, np.abs(es)))
        worst_state = max(np.max(np.abs(np.array(state[k]) - final[k])) for k in "ChAb")
        ok = (lines[0] == header and got.shape == (steps, m + 2)
              and np.array_equal(got[:, 0], np.arange(steps))
              and worst_y < 1e-9 and worst_e < 1e-7 and worst_state < 1e-9)
        print(f"{'ok  ' if ok else 'FAIL'} n={n} m={m} {params}: max |dy| {worst_y:.2e}, "
              f"max rel dE {worst_e:.2e}, max |d state| {worst_state:.2e}")
        failures += 0 if ok else 1
    print(f"{len(CASES) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
