#!/usr/bin/env python3
"""Run a `lif` network directory (written by `resbench export-lif`: meta.json, neurons.csv,
connections.csv, currents.csv, input.csv) in NEST 3.10 — iaf_psc_exp or iaf_psc_alpha neurons
(meta.neuron.model), tsodyks_synapse
connections, step_current_generator inputs, or with meta.input = "poisson" one spike_generator per
channel (grid-exact times from input_spikes.csv) into static synapses — and write NEST's outputs beside it: spikes.csv,
vm.csv (V_m of every neuron for the first meta.vm_ms), states.csv (filtered spike trains at
each readout), connections_final.csv (tsodyks u, x, y after the run) and nest_timing.json.
`resbench replay DIR` then checks that resbench reproduces NEST spike for spike.

    python3 nest_lif.py DIR [--no-vm]

--no-vm skips the multimeter (for a pure timing run; `resbench replay` then needs vm.csv from
an earlier run, or reports the missing file).
"""
import argparse
import json
import os
import resource
import time

import numpy as np
import nest

from export_dir import ExportDir


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--no-vm", action="store_true")
    args = ap.parse_args()
    d = args.dir
    ex = ExportDir(d, "lif")
    meta, X = ex.meta, ex.inputs
    h = float(meta["resolution"])
    n_pat, n_in = X.shape
    on, iv, first = int(meta["onset_step"]), int(meta["interval_steps"]), int(meta["first_readout_step"])
    n_steps = int(meta["n_steps"])
    nrn = meta["neuron"]
    neurons = ex.rows("neurons.csv")
    conns = ex.rows("connections.csv")
    currents = ex.rows("currents.csv")

    nest.ResetKernel()
    nest.set_verbosity("M_ERROR")
    nest.SetKernelStatus({"resolution": h, "local_num_threads": 1})
    t_build = time.process_time()
    common = {k: float(nrn[k]) for k in ("E_L", "tau_m", "C_m", "tau_syn_ex", "tau_syn_in", "V_th", "V_reset", "I_e")}
    model = nrn.get("model", "iaf_psc_exp")
    if model not in ("iaf_psc_exp", "iaf_psc_alpha"):
        raise SystemExit(f"{d}/meta.json: neuron.model is {model!r}, expected iaf_psc_exp or iaf_psc_alpha")
    pop = nest.Create(model, len(neurons), params=common)
    pop.set([{"V_m": float(r["V_m"]), "t_ref": float(r["t_ref_ms"])} for r in neurons])
    poisson = meta.get("input", "current") == "poisson"
    if poisson:
        # one spike_generator per channel; a stamp s is the grid time s·h (emitted in step s − 1)
        stamps = [[] for _ in range(n_in)]
        for r in ex.rows("input_spikes.csv"):
            stamps[int(r["gen"])].append(int(r["stamp"]))
        gens = nest.Create("spike_generator", n_in)
        for c in range(n_in):
            gens[c].set({"spike_times": [round(s * h, 10) for s in stamps[c]]})
    else:
        gens = nest.Create("step_current_generator", n_in)
        times = [round((on + iv * k) * h, 10) for k in range(n_pat)]
        for c in range(n_in):
            gens[c].set({"amplitude_times": times, "amplitude_values": [float(v) for v in X[:, c]]})
    ids = np.array(pop.tolist())
    gids = np.array(gens.tolist())
    # currents (or spike-generator synapses): generator -> neuron, in file order
    if currents:
        nest.Connect(gids[[int(r["gen"]) for r in currents]], ids[[int(r["target"]) for r in currents]], "one_to_one",
                     syn_spec={"synapse_model": "static_synapse",
                               "weight": np.array([float(r["weight"]) for r in currents]),
                               "delay": np.array([float(r["delay_ms"]) for r in currents])})
    # tsodyks synapses, in file order (CSR = creation order per source)
    pre = np.array([int(r["pre"]) for r in conns], dtype=np.int64)
    post = np.array([int(r["post"]) for r in conns], dtype=np.int64)
    if conns:
        spec = {"synapse_model": "tsodyks_synapse"}
        for k, col in (("weight", "weight"), ("delay", "delay_ms"), ("U", "U"), ("u", "u"), ("x", "x"), ("y", "y"),
                       ("tau_psc", "tau_psc"), ("tau_fac", "tau_fac"), ("tau_rec", "tau_rec")):
            spec[k] = np.array([float(r[col]) for r in conns])
        nest.Connect(ids[pre], ids[post], "one_to_one", syn_spec=spec)
    rec = nest.Create("spike_recorder")
    nest.Connect(pop, rec)
    vm_ms = float(meta.get("vm_ms", 50.0))
    mm = None
    if not args.no_vm:
        mm = nest.Create("multimeter", params={"record_from": ["V_m"], "interval": h, "stop": round(vm_ms + h, 10)})
        nest.Connect(mm, pop)
    t_build = time.process_time() - t_build

    c0, w0 = time.process_time(), time.perf_counter()
    nest.Simulate(n_steps * h)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0

    index = {g: i for i, g in enumerate(pop.tolist())}
    ev = rec.get("events")
    spikes = sorted((round(t / h), index[s]) for s, t in zip(ev["senders"], ev["times"]))
    with open(os.path.join(d, "spikes.csv"), "w") as f:
        f.write("index,step\n")
        for step, i in spikes:
            f.write(f"{i},{step}\n")
    if mm is not None:
        mev = mm.get("events")
        with open(os.path.join(d, "vm.csv"), "w") as f:
            f.write("index,step,V_m\n")
            for i, t, v in sorted(zip([index[s] for s in mev["senders"]], mev["times"], mev["V_m"])):
                m = round(float(t) / h) - 1  # the sample at (m+1)·h is the state after step m
                if m < round(vm_ms / h):
                    f.write(f"{i},{m},{float(v)!r}\n")
    # filtered states: Σ exp(−((R − s)·h)/τ) over spike stamps R − W < s < R
    tau, win = float(meta["state_tau_ms"]), int(meta["state_window_steps"])
    per = [[] for _ in neurons]
    for step, i in spikes:
        per[i].append(step)
    per = [np.array(s, dtype=np.int64) for s in per]
    states = np.zeros((n_pat, len(neurons)))
    for k in range(n_pat):
        r = first + iv * k
        for i, s in enumerate(per):
            w = s[(s > r - win) & (s < r)]
            states[k, i] = np.sum(np.exp(-((r - w) * h) / tau))
    np.savetxt(os.path.join(d, "states.csv"), states, delimiter=",", fmt="%.17g")
    # final synapse states, matched to the file rows by (pre, post) (no multapses)
    fin = {}
    if conns:
        sc = nest.GetConnections(source=pop, target=pop, synapse_model="tsodyks_synapse")
        st = sc.get(["source", "target", "u", "x", "y"])
        for s, t, u, x, y in zip(st["source"], st["target"], st["u"], st["x"], st["y"]):
            fin[(index[s], index[t])] = (u, x, y)
    with open(os.path.join(d, "connections_final.csv"), "w") as f:
        f.write("pre,post,u,x,y\n")
        for a, b in zip(pre, post):
            u, x, y = fin[(int(a), int(b))]
            f.write(f"{a},{b},{float(u)!r},{float(x)!r},{float(y)!r}\n")
    timing = {
        "nest_version": nest.__version__,
        "build_cpu_s": t_build,
        "simulate_cpu_s": cpu,
        "simulate_wall_s": wall,
        "steps": n_steps,
        "neurons": len(neurons),
        "synapses": len(conns),
        "spikes": len(spikes),
        "multimeter": mm is not None,
        "input": "poisson" if poisson else "current",
        "neuron_model": model,
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }
    json.dump(timing, open(os.path.join(d, "nest_timing.json"), "w"), indent=1)
    print(json.dumps(timing))


if __name__ == "__main__":
    main()
