#!/usr/bin/env python3
""""Gait phase only" reference (docs/robot.md §5, §7): how much of the GRF a ridge readout gets
from the commanded gait phase alone, without any torque.

Features: a Fourier basis of the commanded phase φ (column `cmd_phase`, cycles),
[1, cos 2πkφ, sin 2πkφ for k = 1..K], optionally × the command amplitude (`cmd_amplitude`,
so that a stop predicts the standing load). Protocol as `resbench run`: the first 80 % of the
samples train, the last 20 % test (chronological); targets min–max scaled per leg with the
training range; ridge λ chosen on the last 20 % of the training part from 1e-6 … 1e-1, then
refitted on all training samples. Prints test R and MSE, mean over the four legs.

Pure Python (no numpy): python3 scripts/gait_phase_only.py datasets/*.csv
"""
import math
import sys

GRF = ["grf_FR", "grf_HR", "grf_FL", "grf_HL"]
K = 8
RIDGES = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1]


def read(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
        rows = [list(map(float, l.split(","))) for l in f if l.strip()]
    col = {h: i for i, h in enumerate(head)}
    if "cmd_phase" not in col:
        raise SystemExit(f"{path}: no cmd_phase column (made before the command columns existed)")
    return rows, col


def features(rows, col):
    out = []
    amp = col.get("cmd_amplitude")
    for r in rows:
        ph = 2 * math.pi * r[col["cmd_phase"]]
        a = r[amp] if amp is not None else 1.0
        f = [1.0, a]
        for k in range(1, K + 1):
            f += [a * math.cos(k * ph), a * math.sin(k * ph)]
        out.append(f)
    return out


def solve(a, b):
    n = len(a)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c and m[r][c] != 0.0:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def fit(x, y, lam):
    d = len(x[0])
    a = [[sum(r[i] * r[j] for r in x) + (lam * len(x) if i == j and i > 0 else 0.0) for j in range(d)] for i in range(d)]
    b = [sum(r[i] * t for r, t in zip(x, y)) for i in range(d)]
    return solve(a, b)


def predict(w, x):
    return [sum(wi * xi for wi, xi in zip(w, r)) for r in x]


def pearson(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    va = sum((x - ma) ** 2 for x in a)
    vb = sum((y - mb) ** 2 for y in b)
    return cov / math.sqrt(va * vb) if va > 0 and vb > 0 else 0.0


def main(paths):
    print(f"{'dataset':40s} {'R':>7s} {'MSE':>9s}")
    for path in paths:
        rows, col = read(path)
        x = features(rows, col)
        n = len(rows)
        ntr = int(round(0.8 * n))
        nfit = int(round(0.8 * ntr))
        rs, mses = [], []
        for g in GRF:
            y = [r[col[g]] for r in rows]
            lo, hi = min(y[:ntr]), max(y[:ntr])
            y = [(v - lo) / (hi - lo) for v in y]
            best = min(RIDGES, key=lambda lam: sum((p - t) ** 2 for p, t in zip(predict(fit(x[:nfit], y[:nfit], lam), x[nfit:ntr]), y[nfit:ntr])))
            w = fit(x[:ntr], y[:ntr], best)
            p = predict(w, x[ntr:])
            t = y[ntr:]
            rs.append(pearson(t, p))
            mses.append(sum((a - b) ** 2 for a, b in zip(t, p)) / len(t))
        print(f"{path:40s} {sum(rs) / 4:7.4f} {sum(mses) / 4:9.5f}")


if __name__ == "__main__":
    main(sys.argv[1:])
