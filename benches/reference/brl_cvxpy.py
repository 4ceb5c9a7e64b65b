"""Reference timing: Clarabel 0.11.1 through CVXPY on the BRL state-feedback LMI.

Measures, for each of the 18 plants in data/compleib/, how long Clarabel takes to solve
the bounded-real-lemma LMI of docs/method.md section 2 (D11 in Psi, X >= 0.1 I,
absolute margin Psi <= -1e-7 I, minimise gamma), once without and once with the decay
region He(AX+BY) + 2 alpha X <= -1e-7 I, alpha = 3.9/10. DIS5 (discrete) is solved on
its exact Tustin image, T = 1 s (method.md section 3). Each solve is repeated REPEATS
times; the medians of Clarabel's own solve_time and of the wall time of the whole
prob.solve() call (CVXPY canonicalisation included) are reported, so that s2c's
end-to-end synthesis time can be compared with a solver-only time; and the median of
building a fresh problem and solving it ("build + solve"), which is what one design costs
a CVXPY user end to end.

gamma is printed beside /work/shared/reference/brl.json as a sanity check (plain:
gamma_clarabel; alpha: brl_alpha["10"]["gamma"]).

Setup and run (from the repository root):
    python3 -m venv /tmp/pyref
    /tmp/pyref/bin/pip install cvxpy clarabel==0.11.1 numpy scipy
    /tmp/pyref/bin/python benches/reference/brl_cvxpy.py
Writes benches/reference/brl_cvxpy_times.json. Set BRL_WAIT_FILE to a path to wait
for (e.g. the end marker of another benchmark) before the timed runs.
"""

import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import clarabel
import cvxpy as cp
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data" / "compleib"
REF = Path("/work/shared/reference/brl.json")
OUT = Path(__file__).resolve().parent / "brl_cvxpy_times.json"
REPEATS = int(os.environ.get("BRL_REPEATS", 15))
EPS = 1e-7  # absolute margin, as brl.json was computed
X_MIN = 0.1
ALPHA = 3.9 / 10.0


def mat(d, key, rows, cols):
    # Empty matrices are stored as [], so fall back to the declared shape.
    m = np.array(d[key], dtype=float)
    return m.reshape(rows, cols) if m.size else np.zeros((rows, cols))


def load(path):
    d = json.loads(path.read_text())
    n = d["dims"]
    nx, nw, nu, nz = n["nx"], n["nw"], n["nu"], n["nz"]
    p = {
        "A": mat(d, "A", nx, nx), "B1": mat(d, "B1", nx, nw), "B": mat(d, "B", nx, nu),
        "C1": mat(d, "C1", nz, nx), "D11": mat(d, "D11", nz, nw),
        "D12": mat(d, "D12", nz, nu),
    }
    if d["time"] == "discrete":
        p = tustin(p, d["sample_time"] or 1.0)
    return d["name"], p


def tustin(p, T):
    # Exact realisation of method.md section 3 (C_c = 2 C_d M, not the paper's C_d M).
    nx = p["A"].shape[0]
    I = np.eye(nx)
    M = np.linalg.inv(I + p["A"])
    Bd = np.hstack([p["B1"], p["B"]])
    Dd = np.hstack([p["D11"], p["D12"]])
    Bc, Cc, Dc = (2 / T) * M @ Bd, 2 * p["C1"] @ M, Dd - p["C1"] @ M @ Bd
    nw = p["B1"].shape[1]
    return {"A": (2 / T) * (p["A"] - I) @ M, "B1": Bc[:, :nw], "B": Bc[:, nw:],
            "C1": Cc, "D11": Dc[:, :nw], "D12": Dc[:, nw:]}


def build(p, alpha):
    A, B1, B, C1, D11, D12 = (p[k] for k in ("A", "B1", "B", "C1", "D11", "D12"))
    nx, nw, nu, nz = A.shape[0], B1.shape[1], B.shape[1], C1.shape[0]
    X = cp.Variable((nx, nx), symmetric=True)
    Y = cp.Variable((nu, nx))
    g = cp.Variable()
    AXBY = A @ X + B @ Y
    He = AXBY + AXBY.T
    CXDY = C1 @ X + D12 @ Y
    Psi = cp.bmat([
        [He, B1, CXDY.T],
        [B1.T, -g * np.eye(nw), D11.T],
        [CXDY, D11, -g * np.eye(nz)],
    ])
    m = nx + nw + nz
    # Psi is symmetric by construction; symmetrising only makes that visible to CVXPY.
    cons = [0.5 * (Psi + Psi.T) << -EPS * np.eye(m), X >> X_MIN * np.eye(nx)]
    if alpha is not None:
        cons.append(He + 2 * alpha * X << -EPS * np.eye(nx))
    return cp.Problem(cp.Minimize(g), cons), g


def measure(p, alpha):
    # End to end as a CVXPY user runs it: build the problem and solve it, a fresh Problem
    # each time (so canonicalisation is paid each time, as in a script or a batch of
    # plants), the counterpart of one s2c `hinf_state_feedback` call.
    e2e_t = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        prob, g = build(p, alpha)
        prob.solve(solver=cp.CLARABEL)
        e2e_t.append(time.perf_counter() - t0)
    prob, g = build(p, alpha)
    solve_t, wall_t = [], []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        prob.solve(solver=cp.CLARABEL)
        wall_t.append(time.perf_counter() - t0)
        solve_t.append(prob.solver_stats.solve_time)
    return {"status": prob.status, "gamma": float(g.value),
            "iterations": prob.solver_stats.num_iters,
            "solve_time_median_s": float(np.median(solve_t)),
            "wall_time_median_s": float(np.median(wall_t)),
            "end_to_end_median_s": float(np.median(e2e_t)),
            # CVXPY caches the canonicalised problem, so only the first call pays for it.
            "wall_time_first_s": wall_t[0]}


def wait_for(path, poll=15, limit=25 * 60):
    # The machine is shared with another benchmark; timing under its load is meaningless.
    t0 = time.time()
    while not Path(path).exists():
        if time.time() - t0 > limit:
            print(f"WARNING: {path} did not appear within {limit} s; timing anyway")
            return False
        time.sleep(poll)
    return True


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def main():
    ref = {q["name"]: q for q in json.loads(REF.read_text())["problems"]}
    plants = [load(f) for f in sorted(DATA.glob("*.json"))]
    waited = None
    if os.environ.get("BRL_WAIT_FILE"):
        waited = wait_for(os.environ["BRL_WAIT_FILE"])
    up_before = uptime()
    print("uptime before:", up_before)
    rows = []
    for name, p in plants:
        r = ref[name]
        rows.append({"problem": name, "compare": r["compare"],
                     "plain": measure(p, None) | {"gamma_ref": r["gamma_clarabel"]},
                     "alpha": measure(p, ALPHA) | {"gamma_ref": r["brl_alpha"]["10"]["gamma"]}})
    up_after = uptime()
    print("uptime after: ", up_after)

    print(f"\n| problem | compare | variant | gamma ours-python | gamma brl.json | rel diff "
          f"| status | iters | Clarabel solve_time median [ms] | CVXPY+Clarabel wall median [ms] "
          f"| first-call wall [ms] | build + solve [ms] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        for v in ("plain", "alpha"):
            s = row[v]
            s["rel_diff"] = abs(s["gamma"] - s["gamma_ref"]) / abs(s["gamma_ref"])
            print(f"| {row['problem']} | {row['compare']} | {v} | {s['gamma']:.10g} "
                  f"| {s['gamma_ref']:.10g} | {s['rel_diff']:.1e} | {s['status']} "
                  f"| {s['iterations']} | {1e3 * s['solve_time_median_s']:.3f} "
                  f"| {1e3 * s['wall_time_median_s']:.3f} | {1e3 * s['wall_time_first_s']:.3f} "
                  f"| {1e3 * s['end_to_end_median_s']:.3f} |")
    medians = {v: {k: float(np.median([row[v][k] for row in rows]))
                   for k in ("solve_time_median_s", "wall_time_median_s", "wall_time_first_s",
                             "end_to_end_median_s")}
               for v in ("plain", "alpha")}
    print("\nmedian over the 18 problems [ms]:")
    for v, m in medians.items():
        print(f"  {v}: Clarabel solve_time {1e3 * m['solve_time_median_s']:.3f}, "
              f"CVXPY+Clarabel wall {1e3 * m['wall_time_median_s']:.3f}, "
              f"first-call wall {1e3 * m['wall_time_first_s']:.3f}, "
              f"build + solve {1e3 * m['end_to_end_median_s']:.3f}")
    versions = {"python": platform.python_version(), "cvxpy": cp.__version__,
                "clarabel": clarabel.__version__, "numpy": np.__version__}
    print("versions:", versions)
    OUT.write_text(json.dumps({
        "what": "BRL state-feedback LMI (method.md s2, absolute margin 1e-7, X >= 0.1 I), "
                "CVXPY + Clarabel default settings; times in seconds, median of "
                f"{REPEATS} solves; alpha variant uses alpha = {ALPHA}",
        "versions": versions, "machine": platform.platform(), "cpus": os.cpu_count(),
        "waited_for_other_benchmark": waited,
        "uptime_before": up_before, "uptime_after": up_after,
        "median_over_problems": medians, "problems": rows}, indent=1) + "\n")
    print("wrote", OUT)


if __name__ == "__main__":
    sys.exit(main())
