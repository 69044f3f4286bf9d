#!/usr/bin/env python3
"""Scaling of the paper's LSM family: CPU time per biological second vs network size, for
resbench, NEST 3.10 and Brian2 (C++ standalone), on the same exported networks. Optional, not
part of CI. Run from the repository root after `cargo build --release`:

    VENV/bin/python scripts/peers/scaling.py \\
        [--brian-python /path/to/venv-brian2/bin/python] [--sizes 30,100,300,1000,3000,10000] \\
        [--out /tmp/resbench-scaling] [--csv docs/perf/scaling.csv]
    target/release/resbench plot-scaling --csv docs/perf/scaling.csv --out docs/perf/scaling.svg

VENV is a venv with nest-simulator 3.10 (`pip install nest-simulator`). Brian2 lives in its own venv (`python3 -m venv V && V/bin/pip install brian2 "numpy<2.3"`:
brian2 2.9.0 does not import with NumPy 2.4, which lacks ndarray.ptp); its C++ standalone mode
needs g++.

The family: N = 12 encoders + n_exc + n_inh liquid neurons, the liquid split 14 : 4 as in the
paper network (N = 30), every other parameter at its default. The connectivity is fixed
in-degree (E->E 2, E->I 2, I->E 1, I->I 1, as the paper network), so recurrent synapses grow
linearly with N (3 per liquid neuron); each encoder reaches 10 % of the excitatory neurons
(the default out-degree rule), so input synapses grow linearly too; every liquid neuron gets
its own 25 Hz Poisson noise. Per size: 1. `resbench export-lsm` writes the network with the
first P samples of datasets/lilibot_flat.csv (P shrinks with N so each point is a few seconds;
bio seconds = t_sim of meta.json) and prints the CPU seconds of resbench's own run of it (the
best of `--repeat` exports for small N); 2. nest_lsm.py runs it in NEST with the replayed noise
(`Simulate` CPU seconds, NEST's own timer, one thread); 3. `resbench replay` compares every
spike, V_m/U_m, state and final synapse with NEST's run (recorded in the CSV: the comparison is
of the same computation); 4. brian2_lsm.py runs it in Brian2's C++ standalone mode (CPU seconds
of the compiled binary, compilation excluded). The 1-minute load average is read just before
each timed run. One row per tool and size.
"""
import argparse
import csv
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PEERS = os.path.join(ROOT, "scripts", "peers")
# patterns (60 ms each) per size: about 1-10 s of NEST per point on this machine
PATTERNS = {30: 1000, 100: 500, 300: 250, 1000: 100, 3000: 40, 10000: 17}
ENCODERS = 12


def split(n):
    """n_exc, n_inh of an N-neuron network (12 encoders, liquid 14 : 4)."""
    liquid = n - ENCODERS
    if liquid < 2:
        raise SystemExit(f"--sizes: {n} is too small (12 encoders + at least 2 liquid neurons)")
    e = round(liquid * 14 / 18)
    return e, liquid - e


def load1():
    return os.getloadavg()[0]


def run(cmd, env=None):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode not in (0, 2):
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit(f"failed ({r.returncode}): {' '.join(cmd)}")
    return r


COLUMNS = ["tool", "kind", "neurons", "synapses", "noise_events", "bio_s", "cpu_s", "spikes", "load1", "check"]


def replay_summary(out, rc):
    """`resbench replay` output as one CSV-safe field: verdict; spikes; V_m/U_m; states; synapses."""
    parts = ["ALL MATCH" if rc == 0 else "MISMATCH"]
    for key, label in (("spikes:", "spikes"), ("V_m/U_m samples:", "V_m/U_m"), ("states:", "states"), ("final synapses:", "final tsodyks")):
        line = next((l for l in out.splitlines() if l.startswith(key)), None)
        if line:
            w = line[len(key):].split()
            parts.append(f"{label} {w[0]}/{w[2]}")
    return "; ".join(parts).replace(",", "")


def write_csv(path, rows):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: row[k] for k in COLUMNS})


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="30,100,300,1000,3000,10000")
    ap.add_argument("--out", default="/tmp/resbench-scaling")
    ap.add_argument("--csv", default=os.path.join(ROOT, "docs", "perf", "scaling.csv"))
    ap.add_argument("--resbench", default=os.path.join(ROOT, "target", "release", "resbench"))
    ap.add_argument("--brian-python", default=sys.executable, help="python of a venv with brian2 (default: this one)")
    ap.add_argument("--dataset", default=os.path.join(ROOT, "datasets", "lilibot_flat.csv"))
    ap.add_argument("--append", action="store_true", help="keep the CSV's rows of the other sizes (re-run or add sizes)")
    ap.add_argument("--repeat", type=int, default=3, help="resbench exports per size up to 1000 neurons (best CPU kept)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    rb = os.path.join(a.out, "resbench")
    subprocess.run(["cp", a.resbench, rb], check=True)  # private copy, immune to rebuilds
    sizes = [int(s) for s in a.sizes.split(",")]
    rows = []
    if a.append and os.path.exists(a.csv):
        with open(a.csv, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["neurons"]) not in sizes or r["kind"] != "lsm"]
    for n in sizes:
        e, i = split(n)
        pats = PATTERNS.get(n, max(10, int(300000 / n)))
        d = os.path.join(a.out, f"lsm{n}")
        best = None
        for _ in range(a.repeat if n <= 1000 else 1):
            l0 = load1()
            r = run([rb, "export-lsm", "--dataset", a.dataset, "--patterns", str(pats), "--seed", "1",
                     "--set", f"n_exc={e}", "--set", f"n_inh={i}", "--out", d], env)
            cpu = float(next(l.split()[1] for l in r.stdout.splitlines() if l.startswith("resbench_lsm_cpu_s")))
            if best is None or cpu < best[0]:
                best = (cpu, l0)
        meta = json.load(open(os.path.join(d, "meta.json")))
        bio = meta["t_sim_ms"] / 1000.0
        with open(os.path.join(d, "connections.csv"), newline="") as f:
            conns = list(csv.DictReader(f))
        synapses = sum(1 for c in conns if c["pre"][:3] in ("enc", ) or c["synapse_model"] == "tsodyks_synapse")
        with open(os.path.join(d, "noise_spikes.csv")) as f:
            noise_events = sum(1 for _ in f) - 1
        base = dict(kind="lsm", neurons=n, synapses=synapses, noise_events=noise_events, bio_s=round(bio, 4))

        l0 = load1()
        r = run([sys.executable, os.path.join(PEERS, "nest_lsm.py"), d, "--noise", "replay"], env)
        nt = json.load(open(os.path.join(d, "nest_timing.json")))
        rep = run([rb, "replay", d], env)
        match = replay_summary(rep.stdout, rep.returncode)
        print(f"N={n}: replay {match}", flush=True)
        rows.append(dict(base, tool="resbench", cpu_s=round(best[0], 6), spikes=meta["resbench_spikes"],
                         load1=round(best[1], 2), check=f"replay vs NEST: {match}"))
        rows.append(dict(base, tool="NEST 3.10", cpu_s=round(nt["simulate_cpu_s"], 6), spikes=nt["spikes"],
                         load1=round(l0, 2), check="Simulate CPU"))

        l0 = load1()
        r = run([a.brian_python, os.path.join(PEERS, "brian2_lsm.py"), d, "--build", os.path.join(a.out, f"brian{n}")], env)
        bt = json.load(open(os.path.join(d, "brian2_timing.json")))
        rows.append(dict(base, tool="Brian2 (C++ standalone)", cpu_s=round(bt["binary_cpu_s"], 6), spikes=bt["spikes"],
                         load1=round(l0, 2), check=f"Brian2 {bt['brian2_version']} binary CPU"))
        for row in rows[-3:]:
            print(f"  {row['tool']:24s} {row['cpu_s']:10.4f} s CPU for {bio:.3f} s bio = "
                  f"{row['cpu_s'] / bio:9.5f} s/s, {row['spikes']} spikes, load {row['load1']}", flush=True)
        rows.sort(key=lambda r: (r["kind"], int(r["neurons"])))
        write_csv(a.csv, rows)  # after every size, so an interrupted run keeps its points

    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    print(f"wrote {a.csv} ({len(rows)} rows); {os.cpu_count()} CPUs, {cpu}")


if __name__ == "__main__":
    main()
