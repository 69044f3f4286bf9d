#!/usr/bin/env python3
"""f–I curve of one iaf_psc_exp neuron with the Maass et al. (2002) constants in NEST 3.10
(tau_m 30 ms, C_m 30 nF, E_L 0, V_th 15 mV, V_reset 13.5 mV, V_m(0) = 13.5 mV, h = 0.1 ms):
spike count in 1000 ms and the first three spike stamps for constant currents I_e (pA) and both
refractory periods. The unit test `snn::iaf_psc_exp::tests::f_i_curve_matches_nest` holds
these numbers.

    python3 nest_lif_fi.py
"""
import nest

nest.set_verbosity("M_ERROR")
for t_ref in (3.0, 2.0):
    for i_e in (15000.0, 15500.0, 17000.0, 20000.0, 30000.0, 60000.0):
        nest.ResetKernel()
        nest.SetKernelStatus({"resolution": 0.1})
        n = nest.Create("iaf_psc_exp", params={"E_L": 0.0, "tau_m": 30.0, "C_m": 30000.0, "tau_syn_ex": 3.0,
                                               "tau_syn_in": 6.0, "V_th": 15.0, "V_reset": 13.5, "V_m": 13.5,
                                               "t_ref": t_ref, "I_e": i_e})
        sr = nest.Create("spike_recorder")
        nest.Connect(n, sr)
        nest.Simulate(1000.0)
        t = sr.get("events")["times"]
        print(f"({t_ref}, {i_e}, {len(t)}, [{', '.join(str(round(x / 0.1)) for x in t[:3])}]),")
