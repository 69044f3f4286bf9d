"""Time ReservoirPy's reservoir on the size of `benches/esn_step.rs` (not part of CI).

100 units, 12 inputs, 5000 steps, sr 0.9, lr 1.0, connectivities 0.1 (ReservoirPy's defaults
otherwise). Set-up: python3 -m venv /tmp/rpy && /tmp/rpy/bin/pip install "reservoirpy>=0.4,<0.5"
Run:    OPENBLAS_NUM_THREADS=1 /tmp/rpy/bin/python scripts/peers/reservoirpy_esn.py
Prints the best of several runs, in microseconds per step.
"""

import sys
import time

import numpy as np
import reservoirpy
from reservoirpy.nodes import Reservoir

UNITS, INPUTS, STEPS, REPEATS = 100, 12, 5000, 7


def main():
    rng = np.random.default_rng(1)
    u = rng.uniform(-1.0, 1.0, size=(STEPS, INPUTS))
    res = Reservoir(UNITS, sr=0.9, lr=1.0, input_connectivity=0.1, rc_connectivity=0.1, seed=1)
    res.run(u[:10])  # initialise the weights outside the timing
    best = float("inf")
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        s = res.run(u)
        best = min(best, time.perf_counter() - t0)
    assert s.shape == (STEPS, UNITS) and np.isfinite(s).all()
    print(f"reservoirpy {reservoirpy.__version__} numpy {np.__version__} python {sys.version.split()[0]}")
    print(f"W: {type(res.W).__name__}; {UNITS} units, {INPUTS} inputs, {STEPS} steps")
    print(f"best of {REPEATS}: {best * 1e3:.2f} ms per run = {best / STEPS * 1e6:.3f} us per step")


if __name__ == "__main__":
    main()
