"""Reference timing: s2c's H-infinity norm against python-control's AB13DD, same run.

Builds seeded random systems (written as s2c plant JSON files whose w -> z channel is the
system), then for each one times
  * s2c:  `s2c::verify::hinf_norm` with default options (two-step level set, rel_tol
          1e-9), through `cargo run --release --example hinf_timing` (median of R calls
          in one process, file reading excluded; the median of that over five processes
          with different memory layouts, LAYOUT_PADS);
  * AB13DD as python-control 0.10.2 `linfnorm` calls it (slycot 0.7.1: equil='S',
          jobd='Z' when D = 0, tol=1e-10), median of R calls of slycot.ab13dd itself,
          so python-control's own Python overhead is not counted against it (in worker
          processes, one per memory layout as for s2c, median over them);
  * AB13DD without balancing and with jobd='D' ("AB13DD plain"), faster on some large
          systems, as a second reference;
  * for n <= 5 also python-control's documented entry point `control.norm(sys, 'inf')`
          end to end (its input checks and Python overhead included), what a
          python-control user pays per call.
and compares the values (relative difference against AB13DD).

Families (nw = nz = 2 unless said):
  compleib  the BRL closed loops (A + B K, B1, C1 + D12 K, D11) of the 17 continuous
            bundled COMPleib problems, K from `s2c synth --compleib NAME --json`
            (default options; DIS5 is discrete and left out), n = 2..5;
  small-n   n = 2..5, ten seeds each: lightly damped modes (zeta in [1e-3, 2e-2],
            omega in [0.5, 200]) in a random orthogonal basis, D = 0.1 * randn;
  modal     n = 64, 160, 316: the same construction (a flexible structure);
  full      n = 64, 160, 316: the same A with B1 = I, C1 = I, D = 0, nw = nz = n
            (COMPleib's default performance channel);
  dense     n = 64, 160, 316: a dense random A shifted to spectral abscissa -0.05.

Setup and run (from the repository root):
    pip install control==0.10.2 slycot==0.7.1 numpy
    python3 benches/reference/hinf_ab13dd.py
Writes benches/reference/hinf_ab13dd_times.json and prints a markdown table.
"""

import os
import pickle

# One thread for the BLAS under slycot and numpy, as s2c runs on one: on the 2-vCPU
# machine a multi-threaded OpenBLAS next to another process made AB13DD's times vary 100x.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import control
import numpy as np
import slycot

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(__file__).resolve().parent / "hinf_ab13dd_times.json"
FAMILIES = ("small-n", "modal", "full", "dense", "compleib")
COMPLEIB = ("NN2", "AC5", "REA2", "NN1", "NN3", "NN4", "NN8", "HE1", "HE2", "DIS2",
            "AC4", "AC15", "AC17", "HF2D12", "HF2D13", "HF2D14", "HF2D18")


def modal(n, rng, nw=2, nz=2, dscale=0.1):
    m = n // 2
    w = np.sort(rng.uniform(0.5, 200.0, m))
    z = rng.uniform(1e-3, 2e-2, m)
    a = np.zeros((n, n))
    for i, (wi, zi) in enumerate(zip(w, z)):
        a[2 * i:2 * i + 2, 2 * i:2 * i + 2] = [[0.0, 1.0], [-wi * wi, -2.0 * zi * wi]]
    if n % 2:
        a[n - 1, n - 1] = -rng.uniform(0.5, 5.0)
    t = np.linalg.qr(rng.standard_normal((n, n)))[0]
    a = t @ a @ t.T
    b = t @ rng.standard_normal((n, nw))
    c = rng.standard_normal((nz, n)) @ t.T
    d = dscale * rng.standard_normal((nz, nw))
    return a, b, c, d


def full(n, rng):
    a, _, _, _ = modal(n, rng)
    return a, np.eye(n), np.eye(n), np.zeros((n, n))


def dense(n, rng):
    a = rng.uniform(-1.0, 1.0, (n, n)) * 2.0 / np.sqrt(n)
    a -= (np.max(np.linalg.eigvals(a).real) + 0.05) * np.eye(n)
    return a, rng.uniform(-1, 1, (n, 2)), rng.uniform(-1, 1, (2, n)), np.zeros((2, 2))


def plant_json(name, a, b, c, d):
    n, nw, nz = a.shape[0], b.shape[1], c.shape[0]
    z = lambda r, k: np.zeros((r, k)).tolist()
    return {
        "name": name, "source": "random (benches/reference/hinf_ab13dd.py)",
        "description": "seeded random system for the H-infinity norm comparison",
        "time": "continuous", "sample_time": None,
        "dims": {"nx": n, "nw": nw, "nu": 1, "nz": nz, "ny": 1},
        "A": a.tolist(), "B1": b.tolist(), "B": z(n, 1), "C1": c.tolist(), "C": z(1, n),
        "D11": d.tolist(), "D12": z(nz, 1), "D21": z(1, nw), "D22": [[0.0]],
    }


# Every timed process is started once per entry, with an environment variable of that many
# bytes: the environment's size moves the stack (and ASLR moves stack and heap anyway), and
# on this machine the same binary's median time per call moved by up to 1.4x with the
# layout (a 5-state loop: 17 or 24 us, a bimodal split, deterministic under `setarch -R`
# for a given layout). The s2c example and a worker process for python-control and AB13DD
# run once per entry; each reported time is the median over them.
LAYOUT_PADS = (0, 24, 48, 72, 96)


def ab13dd(a, b, c, d, repeats, equil, jobd_auto):
    n, m, p = a.shape[0], b.shape[1], c.shape[0]
    jobd = ("Z" if not d.any() else "D") if jobd_auto else "D"
    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        gpeak, fpeak = slycot.ab13dd("C", "I", equil, jobd, n, m, p, a, np.eye(n), b, c, d, 1e-10)
        times.append(time.perf_counter() - t0)
        value = (gpeak, fpeak)
    return value, float(np.median(times))


def main():
    cases = []  # (family, n, seed, repeats)
    for n in (2, 3, 4, 5):
        for seed in range(10):
            cases.append(("small-n", n, seed, 51))
    for n, r in ((64, 5), (160, 3), (316, 1)):
        for fam in ("modal", "full", "dense"):
            cases.append((fam, n, 1, r))
    make = dict(zip(FAMILIES, (modal, modal, full, dense)))
    tmp = Path(tempfile.mkdtemp(prefix="s2c-hinf-"))
    systems, files = [], []
    subprocess.run(["cargo", "build", "--release", "-p", "s2c-cli"], cwd=ROOT, check=True)
    for name in COMPLEIB:
        plant = json.loads((ROOT / "data" / "compleib" / f"{name}.json").read_text())
        out = subprocess.run([str(ROOT / "target" / "release" / "s2c"), "synth", "--compleib", name, "--json"],
                             check=True, capture_output=True, text=True).stdout
        k = np.array(json.loads(out)["K"])
        m = lambda key: np.array(plant[key], dtype=float).reshape(len(plant[key]), -1)
        a = m("A") + m("B") @ k
        c = m("C1") + m("D12") @ k
        b, d = m("B1"), m("D11")
        f = tmp / f"compleib-{name}.json"
        f.write_text(json.dumps(plant_json(f.stem, a, b, c, d)))
        systems.append(("compleib", a.shape[0], name, 501, a, b, c, d))
        files.append(f)
    for fam, n, seed, r in cases:
        rng = np.random.default_rng(1000 * n + 100 * FAMILIES.index(fam) + seed)
        a, b, c, d = make[fam](n, rng)
        f = tmp / f"{fam}-{n}-{seed}.json"
        f.write_text(json.dumps(plant_json(f.stem, a, b, c, d)))
        systems.append((fam, n, seed, r, a, b, c, d))
        files.append(f)
    subprocess.run(["cargo", "build", "--release", "--example", "hinf_timing"], cwd=ROOT, check=True)
    exe = ROOT / "target" / "release" / "examples" / "hinf_timing"
    # The reference side in one worker process per layout too, the same protocol; each
    # system is timed by both sides within seconds of each other, so that a slow phase of
    # the machine (another tenant, clock changes) falls on both alike.
    batch = tmp / "systems.pickle"
    batch.write_bytes(pickle.dumps([(n, r, a, b, c, d) for (_, n, _, r, a, b, c, d) in systems]))
    workers = []
    for pad in LAYOUT_PADS:
        env = dict(os.environ, S2C_LAYOUT_PAD="x" * pad)
        workers.append(subprocess.Popen([sys.executable, __file__, "--worker", str(batch)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True, env=env))
    for w in workers:  # started (imports done) before anything is timed
        assert w.stdout.readline().strip() == "ready"
    rows = []
    for k, ((fam, n, seed, r, a, b, c, d), f) in enumerate(zip(systems, files)):
        # One process per memory layout (see LAYOUT_PADS); the median of their medians.
        runs, ref = [], []
        for pad, w in zip(LAYOUT_PADS, workers):
            env = dict(os.environ, S2C_LAYOUT_PAD="x" * pad)
            line = subprocess.run([str(exe), str(r), str(f)], check=True, capture_output=True,
                                  text=True, env=env).stdout
            runs.append(json.loads(line))
            w.stdin.write(f"{k}\n")
            w.stdin.flush()
            ref.append(json.loads(w.stdout.readline()))
        s2c = dict(runs[0])
        layouts = [x["seconds"] for x in runs]
        s2c["seconds"] = float(np.median(layouts))
        g1, g2 = ref[0]["ab13dd"], ref[0]["ab13dd_plain"]
        t1 = float(np.median([x["ab13dd_seconds"] for x in ref]))
        t2 = float(np.median([x["ab13dd_plain_seconds"] for x in ref]))
        t3s = [x["control_norm_seconds"] for x in ref]
        t3 = float(np.median(t3s)) if n <= 5 else None
        rows.append({
            "family": fam, "n": n, "seed": seed, "repeats": r,
            "s2c": s2c["hinf"], "s2c_seconds": s2c["seconds"], "s2c_seconds_layouts": layouts,
            "ab13dd": g1, "ab13dd_seconds": t1,
            "ab13dd_plain": g2, "ab13dd_plain_seconds": t2,
            "control_norm_seconds": t3,
            "control_norm_seconds_layouts": t3s if n <= 5 else None,
            "rel_diff": abs(s2c["hinf"] - g1) / g1,
        })
        print(f"{fam:8s} n={n:3d} seed={seed}: s2c {s2c['hinf']:.12g} in {s2c['seconds']:.3g} s,"
              f" AB13DD {g1:.12g} in {t1:.3g} s (plain {t2:.3g} s), rel diff {rows[-1]['rel_diff']:.1e}",
              file=sys.stderr)
    for w in workers:
        w.stdin.close()
        w.wait()
    meta = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} logical CPUs",
        "python": platform.python_version(), "numpy": np.__version__,
        "slycot": getattr(slycot, "__version__", "?"), "control": control.__version__,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "load_average": os.getloadavg(),
        "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
    }
    OUT.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    # The table: small systems pooled per n, large ones per case.
    print("| system | n | s2c | AB13DD as linfnorm calls it | speed-up | AB13DD plain |"
          " control.norm(sys, 'inf') | speed-up | max rel. diff |")
    print("|---|---|---|---|---|---|---|---|---|")
    groups = {}
    for row in rows:
        key = (row["family"], "2–5" if row["family"] == "compleib" else row["n"])
        groups.setdefault(key, []).append(row)
    for (fam, n), g in groups.items():
        s = float(np.median([x["s2c_seconds"] for x in g]))
        t1 = float(np.median([x["ab13dd_seconds"] for x in g]))
        t2 = float(np.median([x["ab13dd_plain_seconds"] for x in g]))
        diff = max(x["rel_diff"] for x in g)
        fmt = lambda t: f"{t * 1e6:.1f} µs" if t < 1e-3 else (f"{t * 1e3:.2f} ms" if t < 1 else f"{t:.2f} s")
        label = fam if len(g) == 1 else (
            f"COMPleib BRL loops ({len(g)}, median)" if fam == "compleib" else f"{fam} ({len(g)} seeds, median)")
        t3s = [x["control_norm_seconds"] for x in g if x["control_norm_seconds"] is not None]
        t3 = f"{fmt(float(np.median(t3s)))} | {float(np.median(t3s)) / s:.1f}×" if t3s else "— | —"
        print(f"| {label} | {n} | {fmt(s)} | {fmt(t1)} | {t1 / s:.1f}× | {fmt(t2)} | {t3} | {diff:.1e} |")
    small = [x for x in rows if x["control_norm_seconds"] is not None]
    ratios = sorted(x["control_norm_seconds"] / x["s2c_seconds"] for x in small)
    print(f"\nn <= 5, per system: control.norm / s2c from {ratios[0]:.1f}x to {ratios[-1]:.1f}x,"
          f" median {float(np.median(ratios)):.1f}x; >= 5x on {sum(r >= 5 for r in ratios)} of {len(ratios)}.")


def worker(path):
    """Serves timings of the pickled batch's systems: for each index read from stdin, times
    AB13DD (both ways) and, for n <= 5, control.norm in this process, and writes one JSON
    line."""
    batch = pickle.loads(Path(path).read_bytes())
    print("ready", flush=True)
    for line in sys.stdin:
        n, r, a, b, c, d = batch[int(line)]
        (g1, _), t1 = ab13dd(a, b, c, d, r, "S", True)
        (g2, _), t2 = ab13dd(a, b, c, d, r, "N", False)
        t3 = None
        if n <= 5:  # the small systems and the COMPleib loops
            ss = control.ss(a, b, c, d)
            times = []
            for _ in range(r):
                t0 = time.perf_counter()
                control.norm(ss, p="inf")
                times.append(time.perf_counter() - t0)
            t3 = float(np.median(times))
        print(json.dumps({"ab13dd": g1, "ab13dd_seconds": t1, "ab13dd_plain": g2,
                          "ab13dd_plain_seconds": t2, "control_norm_seconds": t3}), flush=True)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--worker":
        worker(sys.argv[2])
    else:
        main()
