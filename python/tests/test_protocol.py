"""Readout, metrics and the benchmark protocol against closed forms and the built-in models."""

import numpy as np
import pytest

import resbench
from conftest import SYNTHETIC


def numpy_ridge(x, y, k):
    xb = np.hstack([x, np.ones((len(x), 1))])
    return np.linalg.solve(xb.T @ xb + k * np.eye(xb.shape[1]), xb.T @ y)


def test_ridge_equals_the_normal_equations():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(200, 6))
    y = x @ rng.normal(size=(6, 4)) + 0.3 + 0.01 * rng.normal(size=(200, 4))
    r = resbench.Ridge(1e-3).fit(x, y)
    w = numpy_ridge(x, y, 1e-3)
    assert r.solver == "cholesky"
    assert np.allclose(r.weights, w, rtol=0, atol=1e-10)
    assert np.allclose(r.predict(x), np.hstack([x, np.ones((200, 1))]) @ w, atol=1e-10)
    with pytest.raises(ValueError, match="states"):
        r.predict(x[:, :3])


def test_metrics_equal_their_definitions():
    rng = np.random.default_rng(1)
    y = rng.uniform(size=(100, 4))
    p = y + rng.normal(scale=0.1, size=(100, 4))
    m = resbench.metrics(y, p)
    e = y - p
    assert np.isclose(m["mse"], np.mean(e**2), rtol=1e-14)
    assert np.isclose(m["std_pct"], np.mean(100 * np.std(np.abs(e), axis=0)), rtol=1e-12)
    assert np.isclose(m["signed_std"], np.mean(np.std(e, axis=0)), rtol=1e-12)
    r = [np.corrcoef(y[:, i], p[:, i])[0, 1] for i in range(4)]
    assert np.isclose(m["r"], np.mean(r), rtol=1e-12)
    assert np.isclose(m["legs"]["HL"]["r"], r[3], rtol=1e-12)


class PyIdentity:
    """The identity reservoir written in Python."""

    def run(self, inputs):
        return np.array(inputs, copy=True)


KEYS = ["scenario", "seed", "ridge", "val_mse", "n_train", "n_test", "state_dim", "mse", "std_pct", "signed_std", "r", "train_mse", "train_r", "silent"]


def test_python_identity_gets_exactly_the_metrics_of_the_builtin_identity(synthetic):
    kw = dict(scenarios=["clean", "leg_FR", "joint_HL_k"], seeds=[1, 2])
    ours = resbench.benchmark(PyIdentity(), synthetic, **kw)
    builtin = resbench.benchmark(resbench.Identity(), synthetic, **kw)
    assert len(ours) == len(builtin) == 6
    for a, b in zip(ours, builtin):
        assert a["model"] == "PyIdentity" and a["kind"] == "python" and b["kind"] == "identity"
        assert {k: a[k] for k in KEYS} == {k: b[k] for k in KEYS}
        for leg in ("FR", "HR", "FL", "HL"):
            assert a[f"mse_{leg}"] == b[f"mse_{leg}"] and a[f"r_{leg}"] == b[f"r_{leg}"]


def test_identity_benchmark_equals_a_numpy_reimplementation_of_the_protocol(synthetic):
    """Split 80/20, scale by max|τ| on train, min–max targets on train, ridge with bias, test MSE."""
    rec = resbench.benchmark(PyIdentity(), synthetic, scenarios=["clean", "leg_HR"], seeds=[1], ridge=1e-4)
    tau, grf = synthetic.torques, synthetic.grf
    n = len(tau)
    n_tr = int(np.floor(0.8 * n))
    s = np.abs(tau[:n_tr]).max(axis=0)
    lo, hi = grf[:n_tr].min(axis=0), grf[:n_tr].max(axis=0)
    y = (grf - lo) / (hi - lo)
    for r, faulty in zip(rec, [[], [3, 4, 5]]):
        t = tau.copy()
        t[n_tr:, faulty] = 0.0
        x = t / s
        w = numpy_ridge(x[:n_tr], y[:n_tr], 1e-4)
        pred = np.hstack([x, np.ones((n, 1))]) @ w
        assert r["n_train"] == n_tr and r["ridge"] == 1e-4
        # Both sides solve the same normal equations in different operation orders; their
        # condition number here is ≈ 1.3e7, so agreement is expected to ≈ cond·ε ≈ 3e-9
        # relative (measured: 3.5e-9 with numpy 2.4.6), not to 1e-9.
        assert np.isclose(r["mse"], np.mean((y[n_tr:] - pred[n_tr:]) ** 2), rtol=1e-7, atol=0)


def test_readout_selection_picks_the_lowest_validation_mse(synthetic):
    recs = {k: resbench.benchmark(resbench.Esn(units=30), synthetic, scenarios=["clean"], seeds=[1], ridges=[k]) for k in (1e-6, 1.0, 100.0)}
    best = min(recs, key=lambda k: recs[k][0]["val_mse"])
    chosen = resbench.benchmark(resbench.Esn(units=30), synthetic, scenarios=["clean"], seeds=[1], ridges=[1e-6, 1.0, 100.0])
    assert chosen[0]["ridge"] == best and chosen[0]["val_mse"] == recs[best][0]["val_mse"]


def test_a_factory_is_called_with_every_seed_and_builtins_are_rebuilt(synthetic):
    seen = []

    def make(seed):
        seen.append(seed)
        return resbench.Esn(seed=seed, units=20)

    a = resbench.benchmark(make, synthetic, scenarios=["clean"], seeds=[3, 4], ridge=1e-3, name="esn20")
    b = resbench.benchmark(resbench.Esn(units=20), synthetic, scenarios=["clean"], seeds=[3, 4], ridge=1e-3)
    assert seen == [3, 4] and [r["model"] for r in a] == ["esn20", "esn20"]
    assert [r["mse"] for r in a] == [r["mse"] for r in b]
    assert a[0]["mse"] != a[1]["mse"], "the seed reaches the model"


def test_python_errors_and_bad_arguments_surface_as_exceptions(synthetic):
    class Broken:
        def run(self, inputs):
            raise KeyError("boom")

    with pytest.raises(KeyError, match="boom"):
        resbench.benchmark(Broken(), synthetic, seeds=[1])

    class WrongRows:
        def run(self, inputs):
            return inputs[:-1]

    with pytest.raises(RuntimeError, match="states"):
        resbench.benchmark(WrongRows(), synthetic, seeds=[1], ridge=1e-3)
    with pytest.raises(ValueError, match="scenarios"):
        resbench.benchmark(PyIdentity(), synthetic, scenarios=["leg_XX"])
    with pytest.raises(ValueError, match="window"):
        resbench.benchmark(PyIdentity(), synthetic, scenarios=["window_FR_0_5000"])
    with pytest.raises(ValueError, match="model"):
        resbench.benchmark(42, synthetic)
    with pytest.raises(ValueError, match="encoding"):
        resbench.benchmark(PyIdentity(), synthetic, encoding="loud")


def test_default_protocol_runs_clean_and_leg_faults_over_ten_seeds(synthetic):
    recs = resbench.benchmark(resbench.Identity(), SYNTHETIC)
    assert [r["scenario"] for r in recs[::10]] == ["clean", "leg_FR", "leg_HR", "leg_FL", "leg_HL"]
    assert [r["seed"] for r in recs[:10]] == list(range(1, 11))
    assert recs[0]["ridge"] in (1e-6, 1e-4, 1e-3, 1e-2, 1e-1)
