#!/usr/bin/env python3
"""Run a network directory (the format of tests/fixtures/nest-replay-n200: connections.csv,
noise_spikes.csv, input.csv, meta.json) in NEST 3.10 and write NEST's outputs beside it:
spikes.csv, spike_counts.csv, states.csv, states_last.csv, vm_first50ms.csv,
connections_final.csv, and nest_timing.json. `resbench replay DIR` then checks that resbench
reproduces NEST on that network spike for spike.

    python3 nest_lsm.py DIR [--noise replay|poisson]

--noise replay (default) feeds the recorded noise spikes through spike_generators, so the run is
exactly comparable; --noise poisson uses NEST's own poisson_generator (rate from meta.json) for a
pure timing of the paper's network as the authors would have run it (outputs are then not
comparable spike for spike, and are written with a `poisson_` prefix).
"""
import argparse
import csv
import json
import os
import resource
import time

import numpy as np
import nest

from export_dir import ExportDir, LsmProtocol


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--noise", choices=["replay", "poisson"], default="replay")
    args = ap.parse_args()
    d = args.dir
    ex = ExportDir(d, "lsm")
    meta, X, proto = ex.meta, ex.inputs, LsmProtocol(ex.meta)
    p = proto.args
    h = proto.h
    n_pat = X.shape[0]
    t0, stim_i, stim_l, rd = proto.t0, proto.stim_interval, proto.stim_length, float(p["readout_delay"])
    tau = float(p["tau"])
    window = float(meta.get("readout_window_ms") or 3 * tau)
    t_sim = proto.t_sim
    izh = proto.izh

    conns = ex.rows("connections.csv")
    labels = sorted({c["pre"] for c in conns} | {c["post"] for c in conns})
    def count(prefix):
        return len([l for l in labels if l.startswith(prefix) and l[len(prefix):].isdigit()])
    n_enc, n_e, n_i = count("enc"), count("E"), count("I")

    nest.ResetKernel()
    nest.set_verbosity("M_ERROR")
    nest.SetKernelStatus({"resolution": h, "local_num_threads": 1, "rng_seed": int(p.get("seed", 1))})
    neuron = {"a": izh["a"], "b": izh["b"], "c": izh["c"], "d": izh["d"]}
    t_build = time.process_time()
    enc = nest.Create("izhikevich", n_enc, params=neuron)
    exc = nest.Create("izhikevich", n_e, params=neuron)
    inh = nest.Create("izhikevich", n_i, params=neuron) if n_i else None
    if proto.u_init_nest2:
        for pop in (enc, exc, inh):
            if pop is not None:
                pop.U_m = 0.0
    gens = nest.Create("step_current_generator", n_enc)
    hold = proto.hold
    for c in range(n_enc):
        times, values = [], []
        for k in range(n_pat):
            o = round(t0 + stim_i * k, 10)
            times.append(o)
            values.append(float(X[k, c]))
            if not hold:
                times.append(round(o + stim_l, 10))
                values.append(0.0)
        gens[c].set({"amplitude_times": times, "amplitude_values": values})

    node = {}
    for i in range(n_enc):
        node[f"gen{i}"] = gens[i]
        node[f"enc{i}"] = enc[i]
    for i in range(n_e):
        node[f"E{i}"] = exc[i]
    for i in range(n_i):
        node[f"I{i}"] = inh[i]

    liquid = [f"E{i}" for i in range(n_e)] + [f"I{i}" for i in range(n_i)]
    if args.noise == "replay":
        noise_times = {t: [] for t in liquid}
        with open(os.path.join(d, "noise_spikes.csv"), newline="") as f:
            for r in csv.DictReader(f):
                noise_times[r["target"]].append((int(r["stamp_step"]), int(r["multiplicity"])))
        sgs = nest.Create("spike_generator", len(liquid))
        for j, t in enumerate(liquid):
            ev = noise_times[t]
            sgs[j].set({"spike_times": [round(s * h, 10) for s, _ in ev], "spike_multiplicities": [int(m) for _, m in ev]})
            node[f"noise{j}"] = sgs[j]
            node[f"noiseJ{j}"] = sgs[j]
    else:
        pg = nest.Create("poisson_generator", params={"rate": float(p.get("noise_rate", 25.0))})
        for j in range(len(liquid)):
            node[f"noise{j}"] = pg
            node[f"noiseJ{j}"] = pg

    for c in conns:
        syn = {"synapse_model": c["synapse_model"], "weight": float(c["weight"]), "delay": float(c["delay_ms"])}
        if c["synapse_model"] == "tsodyks_synapse":
            for k in ("U", "u", "x", "y", "tau_psc", "tau_fac", "tau_rec"):
                syn[k] = float(c[k])
        nest.Connect(node[c["pre"]], node[c["post"]], "one_to_one", syn_spec=syn)

    rec = nest.Create("spike_recorder")
    pops = [enc, exc] + ([inh] if inh is not None else [])
    for pop in pops:
        nest.Connect(pop, rec)
    vm_until = min(50.0, t_sim)
    mm = nest.Create("multimeter", params={"record_from": ["V_m", "U_m"], "interval": h, "stop": vm_until})
    for pop in pops:
        nest.Connect(mm, pop)
    t_build = time.process_time() - t_build

    c0, w0 = time.process_time(), time.perf_counter()
    nest.Simulate(t_sim)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0

    prefix = "" if args.noise == "replay" else "poisson_"
    gid_index = {}
    for k, pop in enumerate(pops):
        base = sum(len(q) for q in pops[:k])
        for j, g in enumerate(pop.tolist()):
            gid_index[g] = base + j
    ev = rec.get("events")
    spikes = sorted((round(t / h), gid_index[s]) for s, t in zip(ev["senders"], ev["times"]))
    with open(os.path.join(d, prefix + "spikes.csv"), "w") as f:
        f.write("index,step,time_ms\n")
        for step, idx in spikes:
            f.write(f"{idx},{step},{round(step * h, 10)}\n")
    # liquid states of the E neurons (docs/nest-semantics.md §1.9), integer step grid
    n_win = round(window / h)
    e_spikes = [[] for _ in range(n_e)]
    for step, idx in spikes:
        if n_enc <= idx < n_enc + n_e:
            e_spikes[idx - n_enc].append(step)
    e_spikes = [np.array(s, dtype=np.int64) for s in e_spikes]
    states = np.zeros((n_pat, n_e))
    states_last = np.zeros((n_pat, n_e))
    for k in range(n_pat):
        r = round((t0 + stim_i * k + stim_l + rd) / h)
        for i, s in enumerate(e_spikes):
            w = s[(s > r - n_win) & (s < r)]
            states[k, i] = np.sum(np.exp(-((r - w) * h) / tau))
            past = s[s <= r]
            states_last[k, i] = np.exp(-((r - past[-1]) * h) / tau) if len(past) else 0.0
    np.savetxt(os.path.join(d, prefix + "states.csv"), states, delimiter=",", fmt="%.17g")
    np.savetxt(os.path.join(d, prefix + "states_last.csv"), states_last, delimiter=",", fmt="%.17g")
    mev = mm.get("events")
    with open(os.path.join(d, prefix + "vm_first50ms.csv"), "w") as f:
        f.write("index,time_ms,V_m,U_m\n")
        rows = sorted(zip([gid_index[s] for s in mev["senders"]], mev["times"], mev["V_m"], mev["U_m"]))
        for idx, t, v, u in rows:
            f.write(f"{idx},{round(float(t), 10)},{float(v)!r},{float(u)!r}\n")
    with open(os.path.join(d, prefix + "connections_final.csv"), "w") as f:
        cols = ["pre", "post", "synapse_model", "weight", "delay_ms", "U", "u", "x", "y", "tau_psc", "tau_fac", "tau_rec"]
        f.write(",".join(cols) + "\n")
        # NEST sorts its connections by source before the first step, so a SynapseCollection
        # kept from Connect no longer points at the same synapses: read the final states with
        # GetConnections and match them to the file's rows by (pre, post, weight, delay, U,
        # tau_fac, tau_rec), all unchanged by the run (a multapse's copies in creation order).
        label = {}
        for name, col in node.items():
            if name[:3] in ("enc",) or name[:1] in ("E", "I"):
                label[col.tolist()[0]] = name
        key = lambda pre, post, w, d, U, tf, tr: (pre, post, float(w), round(float(d), 10), float(U), float(tf), float(tr))
        fin = {}
        sc = nest.GetConnections(synapse_model="tsodyks_synapse")
        if len(sc):
            st = sc.get(["source", "target", "weight", "delay", "U", "tau_fac", "tau_rec", "u", "x", "y"])
            for i in range(len(st["source"])):
                k = key(label[st["source"][i]], label[st["target"][i]], *(st[n][i] for n in ("weight", "delay", "U", "tau_fac", "tau_rec")))
                fin.setdefault(k, []).append((st["u"][i], st["x"][i], st["y"][i]))
        for c in conns:
            row = dict(c)
            if c["synapse_model"] == "tsodyks_synapse":
                got = fin[key(c["pre"], c["post"], c["weight"], c["delay_ms"], c["U"], c["tau_fac"], c["tau_rec"])].pop(0)
                row["u"], row["x"], row["y"] = (repr(float(v)) for v in got)
            f.write(",".join(str(row[k]) for k in cols) + "\n")
    timing = {
        "nest_version": nest.__version__,
        "noise": args.noise,
        "build_cpu_s": t_build,
        "simulate_cpu_s": cpu,
        "simulate_wall_s": wall,
        "steps": round(t_sim / h),
        "spikes": len(spikes),
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }
    json.dump(timing, open(os.path.join(d, prefix + "nest_timing.json"), "w"), indent=1)
    print(json.dumps(timing))


if __name__ == "__main__":
    main()
