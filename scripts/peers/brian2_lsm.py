#!/usr/bin/env python3
"""Run a network directory written by `resbench export-lsm` (connections.csv, noise_spikes.csv,
input.csv, meta.json; the format nest_lsm.py reads) in Brian2's C++ standalone mode and time it.
Writes brian2_timing.json beside the network and prints it.

    python3 brian2_lsm.py DIR [--build DIR]

The model is the one nest_lsm.py builds, written out in Brian2 equations:

* izhikevich neurons (a, b, c, d from meta.json), forward Euler on the 0.1 ms grid with both
  updates from the old state (NEST's consistent_integration):
      V += h (0.04 V^2 + 5 V + 140 - U + I),   U += h a (b V_old - U_old);
  V >= 30 mV: V = c, U += d. Initial V = -65, U = -13 (u_init nest3) or 0 (nest2).
* encoder currents: the step_current_generator amplitudes of input.csv as a TimedArray on the
  grid, pattern k applied from onset_k + gen_delay for stim_length (or to the next onset with
  gap = hold), as NEST's generator -> encoder connection delivers them.
* static synapses (encoder -> liquid, noise -> liquid): V_post += w after the connection's delay.
* tsodyks_synapse (liquid -> liquid) with NEST's event-driven update at each presynaptic spike
  (h = interval since the synapse's previous spike; P_uu = exp(-h/tau_fac) or 0 if tau_fac = 0,
  P_yy = exp(-h/tau_psc), P_zz = exp(-h/tau_rec), P_xy = ((P_zz-1) tau_rec - (P_yy-1) tau_psc) /
  (tau_psc - tau_rec)): u *= P_uu; x += P_xy y + (1-P_zz)(1-x-y); y *= P_yy; u += U (1-u);
  dy = u x; x -= dy; y += dy; V_post += w dy (applied after the delay; the intervals between a
  synapse's arrivals equal those between its spikes, so the state sequence is the same).
* noise: the recorded Poisson events of noise_spikes.csv from a SpikeGeneratorGroup (an event of
  multiplicity m is sent by m copies of the source), through the exported noise connections.

Not spike-identical to NEST: Brian2's default schedule applies synaptic input after the
threshold test of the step (NEST adds it before), and its compiler flags (-O3 -ffast-math) may
reorder float arithmetic. The run is the same network, inputs and noise events, so the work per
biological second is comparable; the spike count is written for that check.

Timing: CPU seconds (user + system) of the compiled standalone binary, which loads the network
from disk and runs the simulation; compilation is excluded. Brian2's own run-loop wall time
(last_run_info.txt) is written too.
"""
import argparse
import csv
import json
import os
import resource
import shutil
import tempfile

import numpy as np

from export_dir import ExportDir, LsmProtocol


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--build", help="standalone build directory (default: a temporary one, removed after)")
    args = ap.parse_args()
    d = args.dir

    import brian2 as b2

    ex = ExportDir(d, "lsm")
    meta, X, proto = ex.meta, ex.inputs, LsmProtocol(ex.meta)
    p = proto.args
    h = proto.h
    n_pat, n_ch = X.shape
    t0, stim_i, stim_l = proto.t0, proto.stim_interval, proto.stim_length
    gen_delay = proto.gen_delay
    hold = proto.hold
    t_sim = proto.t_sim
    n_steps = int(round(t_sim / h))
    izh = proto.izh
    n_e, n_i = int(meta["n_exc"]), int(meta["n_inh"])
    n_liq = n_e + n_i

    # encoder current on the grid: value used in the Euler step m (cf. nest_lsm.py's generators)
    cur = np.zeros((n_steps + 1, n_ch))
    for k in range(n_pat):
        on = int(round((t0 + stim_i * k + gen_delay) / h))
        off = int(round((t0 + stim_i * (k + 1) + gen_delay) / h)) if hold else int(round((t0 + stim_i * k + stim_l + gen_delay) / h))
        cur[min(on, n_steps + 1):min(off, n_steps + 1), :] = X[k, :]

    def index(label):
        for prefix, base in (("enc", None), ("E", 0), ("I", n_e)):
            if label.startswith(prefix) and label[len(prefix):].isdigit():
                return ("enc", int(label[len(prefix):])) if base is None else ("liq", base + int(label[len(prefix):]))
        if label.startswith("noise") and label[5:].isdigit():
            return ("noise", int(label[5:]))
        if label.startswith("gen") and label[3:].isdigit():
            return ("gen", int(label[3:]))
        raise ValueError(f"connections.csv: unknown node label {label!r}")

    static_enc, static_noise, tsod = [], [], []
    with open(os.path.join(d, "connections.csv"), newline="") as f:
        for r in csv.DictReader(f):
            (ks, s), (kt, t) = index(r["pre"]), index(r["post"])
            w, dl = float(r["weight"]), float(r["delay_ms"])
            if ks == "gen":
                continue  # generator -> encoder: the TimedArray above
            if r["synapse_model"] == "tsodyks_synapse":
                tsod.append((s, t, w, dl, *(float(r[k]) for k in ("U", "u", "x", "y", "tau_psc", "tau_fac", "tau_rec"))))
            elif ks == "enc":
                static_enc.append((s, t, w, dl))
            elif ks == "noise":
                static_noise.append((s, t, w, dl))
            else:
                raise ValueError(f"connections.csv: unexpected static synapse {r['pre']} -> {r['post']}")

    ev_idx, ev_t, mult_max = [], [], 1
    with open(os.path.join(d, "noise_spikes.csv"), newline="") as f:
        for r in csv.DictReader(f):
            j = index(r["target"])[1]
            m = int(r["multiplicity"])
            mult_max = max(mult_max, m)
            for c in range(m):
                ev_idx.append(j + c * n_liq)
                ev_t.append(int(r["stamp_step"]) * h)

    build = args.build or tempfile.mkdtemp(prefix="brian2-lsm-")
    b2.set_device("cpp_standalone", directory=build, build_on_run=False)
    b2.prefs.devices.cpp_standalone.openmp_threads = 0
    b2.defaultclock.dt = h * b2.ms
    ms = b2.ms
    ns = {"a": izh["a"], "b": izh["b"], "c": izh["c"], "d": izh["d"], "ms": ms}
    eqs = """
    dv/dt = (0.04*v**2 + 5*v + 140 - u + I) / ms : 1
    du/dt = a*(b*v - u) / ms : 1
    I : 1
    """
    u0 = 0.0 if proto.u_init_nest2 else -13.0
    Igen = b2.TimedArray(cur, dt=h * ms)
    enc = b2.NeuronGroup(n_ch, eqs.replace("I : 1", "I = Igen(t, i) : 1"), threshold="v >= 30", reset="v = c; u += d",
                         method="euler", namespace=dict(ns, Igen=Igen))
    liq = b2.NeuronGroup(n_liq, eqs, threshold="v >= 30", reset="v = c; u += d", method="euler", namespace=ns)
    for g in (enc, liq):
        g.v = -65.0
        g.u = u0

    def static(src, rows):
        a = np.array(rows, dtype=float).reshape(-1, 4)
        s = b2.Synapses(src, liq, "w : 1", on_pre="v_post += w")
        s.connect(i=a[:, 0].astype(int), j=a[:, 1].astype(int))
        s.w = a[:, 2]
        s.delay = a[:, 3] * ms
        return s

    noise = b2.SpikeGeneratorGroup(n_liq * mult_max, np.array(ev_idx, dtype=int), np.array(ev_t) * ms)
    noise_rows = [(s + c * n_liq, t, w, dl) for c in range(mult_max) for (s, t, w, dl) in static_noise]
    syn_noise = static(noise, noise_rows)
    syn_enc = static(enc, static_enc)
    a = np.array(tsod, dtype=float).reshape(-1, 11)
    stp = b2.Synapses(liq, liq, """w : 1
        U : 1
        uu : 1
        x : 1
        y : 1
        tau_psc : 1
        tau_fac : 1
        tau_rec : 1
        tlast : 1""", on_pre="""hh = t/ms - tlast
        Pyy = exp(-hh/tau_psc)
        Pzz = exp(-hh/tau_rec)
        zz = 1 - x - y
        uu = uu*int(tau_fac > 0)*exp(-hh/(tau_fac + int(tau_fac <= 0)))
        x += ((Pzz - 1)*tau_rec - (Pyy - 1)*tau_psc)/(tau_psc - tau_rec)*y + (1 - Pzz)*zz
        y = y*Pyy
        uu += U*(1 - uu)
        dy = uu*x
        x -= dy
        y += dy
        v_post += w*dy
        tlast = t/ms""",
        namespace={"ms": ms})
    stp.connect(i=a[:, 0].astype(int), j=a[:, 1].astype(int))
    stp.w, stp.delay = a[:, 2], a[:, 3] * ms
    stp.U, stp.uu, stp.x, stp.y = a[:, 4], a[:, 5], a[:, 6], a[:, 7]
    stp.tau_psc, stp.tau_fac, stp.tau_rec = a[:, 8], a[:, 9], a[:, 10]
    stp.tlast = 0.0
    mon_enc = b2.SpikeMonitor(enc, record=False)
    mon_liq = b2.SpikeMonitor(liq, record=False)
    b2.run(t_sim * ms, namespace={})
    b2.device.build(directory=build, compile=True, run=False)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b2.device.run(directory=build, with_output=False)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    timing = {
        "brian2_version": b2.__version__,
        "binary_cpu_s": cpu,
        "run_loop_wall_s": float(b2.device._last_run_time),
        "steps": n_steps,
        "spikes": int(mon_enc.num_spikes) + int(mon_liq.num_spikes),
        "synapses": len(static_enc) + len(tsod),
        "noise_events": len(ev_t),
    }
    json.dump(timing, open(os.path.join(d, "brian2_timing.json"), "w"), indent=1)
    print(json.dumps(timing))
    if not args.build:
        shutil.rmtree(build, ignore_errors=True)


if __name__ == "__main__":
    main()
