#!/usr/bin/env python3
"""Regenerates the malformed NEST replay directories under nest/ (`resbench replay DIR`).
Run from this folder: python3 make_nest.py. Two small well-formed directories, nest/lsm_base
(the LSM's format, tests/fixtures/nest-replay-n200/README.md) and nest/lif_base (the `lif`
format, tests/fixtures/nest-lif-n200/README.md), replay with ALL MATCH (no input, so no spike:
the files agree with resbench's run); every other directory is one of them with one defect, and
cases.toml says what the error must name (file, row, column)."""
import json, os, shutil

LSM_META = {
    "args": {"u_init": "nest3", "stim_interval": 60.0, "stim_length": 50.0, "readout_delay": 10.0,
             "tau": 20.0, "gap": "zero", "resolution": 0.1},
    "n_patterns": 2, "t0_ms": 0.1, "n_steps": 1210, "t_sim_ms": 121.0, "readout_window_ms": 60.0,
    "izhikevich": {"a": 0.02, "b": 0.2, "c": -65.0, "d": 2.0},
}
STP = "0.5,0.5,1.0,0.0,2.0,1.0,800.0"
LSM = {
    "meta.json": json.dumps(LSM_META, indent=1) + "\n",
    "connections.csv": "pre,post,synapse_model,weight,delay_ms,U,u,x,y,tau_psc,tau_fac,tau_rec\n"
        "enc0,E0,static_synapse,300.0,1.5,,,,,,,\n"
        "gen0,enc0,static_synapse,1.0,1.0,,,,,,,\n"
        "noise0,E0,static_synapse,1.0,1.0,,,,,,,\n"
        f"E0,I0,tsodyks_synapse,50.0,1.0,{STP}\n",
    "input.csv": "0.0\n0.0\n",
    "noise_spikes.csv": "target,stamp_step,time_ms,multiplicity\nE0,100,10.0,1\nE0,500,50.0,1\n",
    "spikes.csv": "index,step,time_ms\n",
    "states.csv": "0\n0\n",
    "states_last.csv": "0\n0\n",
    "connections_final.csv": "pre,post,synapse_model,weight,delay_ms,U,u,x,y,tau_psc,tau_fac,tau_rec\n"
        "enc0,E0,static_synapse,300.0,1.5,,,,,,,\n"
        f"E0,I0,tsodyks_synapse,50.0,1.0,{STP}\n",
}

params = json.load(open("../fixtures/nest-lif-n200/meta.json"))["params"]
LIF_META = {
    "kind": "lif", "input": "current", "n_patterns": 2, "n_steps": 1020, "onset_step": 10,
    "interval_steps": 500, "first_readout_step": 520, "state_tau_ms": 30.0,
    "state_window_steps": 2000, "vm_ms": 10.0,
    "neuron": {"model": "iaf_psc_exp", "E_L": 0.0, "tau_m": 30.0, "C_m": 30000.0, "tau_syn_ex": 3.0,
               "tau_syn_in": 6.0, "V_th": 15.0, "V_reset": 13.5, "I_e": 13500.0},
    "params": params,
}
LIF = {
    "meta.json": json.dumps(LIF_META, indent=1) + "\n",
    "neurons.csv": "index,type,V_m,t_ref_ms\n0,E,14.0,3.0\n1,I,14.0,2.0\n",
    "connections.csv": "pre,post,weight,delay_ms,U,u,x,y,tau_psc,tau_fac,tau_rec\n"
        "0,1,100.0,1.5,0.5,0.0,1.0,0.0,3.0,10.0,100.0\n1,0,-100.0,0.8,0.25,0.0,1.0,0.0,6.0,20.0,700.0\n",
    "currents.csv": "gen,target,weight,delay_ms\n0,0,30.0,1.0\n0,1,30.0,1.0\n",
    "input.csv": "0.0\n0.0\n",
    "spikes.csv": "index,step\n",
    "vm.csv": "index,step,V_m\n",
    "connections_final.csv": "pre,post,u,x,y\n0,1,0.0,1.0,0.0\n1,0,0.0,1.0,0.0\n",
}

def write(name, files):
    d = os.path.join("nest", name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for f, text in files.items():
        if text is not None:
            with open(os.path.join(d, f), "w") as out:
                out.write(text)

def case(name, base, **changes):
    files = dict(base)
    files.update({f.replace("__", "."): t for f, t in changes.items()})
    write(name, files)

write("lsm_base", LSM)
write("lif_base", LIF)
# the LSM's files
case("lsm_short_noise_row", LSM, noise_spikes__csv="target,stamp_step,time_ms,multiplicity\nE0,100,10.0,1\nE0\n")
case("lsm_short_vm_row", LSM, vm_first50ms__csv="index,time_ms,V_m,U_m\n0,0.1,-65.3,-13.0\n0,0.2,-65.59364\n")
case("lsm_short_spike_row", LSM, spikes__csv="index,step,time_ms\n7,25,2.5\n7\n")
case("lsm_missing_column", LSM, noise_spikes__csv="target,time_ms,multiplicity\nE0,10.0,1\n")
case("lsm_bad_weight", LSM, connections__csv=LSM["connections.csv"].replace("gen0,enc0,static_synapse,1.0", "gen0,enc0,static_synapse,one"))
case("lsm_empty_tsodyks_cell", LSM, connections__csv=LSM["connections.csv"].replace(",800.0\n", ",\n"))
case("lsm_bad_state", LSM, states__csv="0\nzero\n")
case("lsm_short_final_row", LSM, connections_final__csv=LSM["connections_final.csv"] + "E0,I0,tsodyks_synapse\n")
case("lsm_missing_input", LSM, input__csv=None)
# the lif files
case("lif_short_neuron_row", LIF, neurons__csv="index,type,V_m,t_ref_ms\n0,E,14.0,3.0\n1,I,14.0\n")
case("lif_bad_vm", LIF, vm__csv="index,step,V_m\n0,0,14.9\n1,0,abc\n")
case("lif_missing_column", LIF, currents__csv="gen,target,weight\n0,0,30.0\n")
case("lif_ragged_input", LIF, input__csv="0.0\n0.0,1.0\n")
case("lif_missing_final", LIF, connections_final__csv=None)
case("lif_unknown_model", LIF, meta__json=json.dumps({**LIF_META, "neuron": {**LIF_META["neuron"], "model": "iaf_cond_alpha"}}, indent=1) + "\n")
