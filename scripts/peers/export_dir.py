"""Reading a network directory that `resbench export-lsm` or `resbench export-lif` wrote (the
formats of tests/fixtures/nest-replay-n200/ and tests/fixtures/nest-lif-n200/, see their
READMEs), for the peers scripts that run it in another simulator."""

import csv
import json
import os

import numpy as np


def rows(path):
    """The rows of a CSV file with a header, as dicts."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class ExportDir:
    """A directory's meta.json and input.csv (one row per pattern, one column per channel), and
    its other files by name. `kind` is "lsm" (export-lsm, whose meta.json has no "kind") or
    "lif"; another kind is an error naming the file."""

    def __init__(self, d, kind):
        self.dir = d
        path = os.path.join(d, "meta.json")
        with open(path) as f:
            self.meta = json.load(f)
        found = self.meta.get("kind", "lsm")
        if found != kind:
            raise SystemExit(f"{path}: a {found} directory; this script runs {kind} directories")
        self.inputs = np.loadtxt(os.path.join(d, "input.csv"), delimiter=",", ndmin=2)

    def path(self, name):
        return os.path.join(self.dir, name)

    def rows(self, name):
        return rows(self.path(name))


class LsmProtocol:
    """An LSM directory's stimulus protocol and engine settings: meta.json's "args" with the
    exporter's defaults (docs/models.md §2.2)."""

    def __init__(self, meta):
        p = meta["args"]
        self.args = p
        self.h = float(p.get("resolution", 0.1))
        self.t0 = float(meta.get("t0_ms", 0.1))
        self.stim_interval = float(p["stim_interval"])
        self.stim_length = float(p["stim_length"])
        self.gen_delay = float(p.get("gen_delay", 1.0))
        self.hold = p.get("gap", "zero") == "hold"
        self.t_sim = float(meta["t_sim_ms"])
        self.izh = meta["izhikevich"]
        self.u_init_nest2 = p.get("u_init", "nest3") == "nest2"
