# Type stubs of the resbench package (the extension `resbench._native` and the model classes
# made from its registry). tests/test_stubs.py checks that every registered kind is declared here.
from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64Array = npt.NDArray[np.float64]
Path = Union[str, PathLike]
Record = Dict[str, Any]

__version__: str

class Dataset:
    """A GRF dataset: `t` (n, s), `torques` (n × 12, N·m), `grf` (n × 4, N)."""
    def __init__(self, t: ArrayLike, torques: ArrayLike, grf: ArrayLike, source: str = "python") -> None: ...
    @property
    def t(self) -> F64Array: ...
    @property
    def torques(self) -> F64Array: ...
    @property
    def grf(self) -> F64Array: ...
    @property
    def torque_names(self) -> List[str]: ...
    @property
    def grf_names(self) -> List[str]: ...
    @property
    def source(self) -> str: ...
    @property
    def sidecar_json(self) -> Optional[str]: ...
    @property
    def sample_period(self) -> float: ...
    def head(self, n: int) -> Dataset: ...
    def save(self, path: Path) -> None: ...
    def __len__(self) -> int: ...

def load_dataset(path: Path) -> Dataset:
    """Read a dataset CSV; errors (ValueError/OSError) name the file, row and column."""

def simulate(
    out: Optional[Path] = None,
    *,
    terrain: str = "flat",
    samples: int = 5000,
    seed: int = 1,
    sampling: str = "mean",
    torque_sampling: Optional[str] = None,
    grf_sampling: Optional[str] = None,
    commands: bool = False,
    friction_patches: bool = False,
    pushes: bool = False,
    payload_steps: bool = False,
    torque_noise_pct: float = 0.0,
    freq_change: float = 0.0,
    speed_change: float = 0.0,
    change_interval: float = 10.0,
    payload: float = 0.0,
    friction: Optional[float] = None,
) -> Dataset:
    """Simulate the quadruped and record a dataset (the options of `resbench simulate`)."""

class Stepper:
    """A model's streaming state: `step(row)` gives the rows of `run` one at a time."""
    def step(self, row: ArrayLike, out: Optional[F64Array] = None) -> Optional[F64Array]: ...
    @property
    def input_dim(self) -> int: ...
    @property
    def state_dim(self) -> int: ...
    @property
    def samples(self) -> int: ...

class Model:
    """A built reservoir of a registered kind; the classes below are its subclasses."""
    KIND: str
    PARAMS: Tuple[str, ...]
    def __new__(cls, kind: str, seed: int = 1, input_dim: int = 12, params: Optional[Dict[str, Any]] = None) -> Model: ...
    def run(self, inputs: ArrayLike) -> F64Array:
        """Encoded inputs (n × input_dim) → states (n × state_dim), float64, from a fresh state."""
    def start(self) -> Stepper: ...
    def encode(self, dataset: Dataset, train_frac: float = 0.8) -> F64Array: ...
    @property
    def kind(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def params(self) -> Dict[str, Any]: ...
    @property
    def input_dim(self) -> int: ...
    @property
    def state_dim(self) -> int: ...
    @property
    def neurons(self) -> int: ...
    @property
    def washout(self) -> int: ...
    @property
    def spiking(self) -> bool: ...
    @property
    def encoding(self) -> Tuple[float, float]: ...

# --- model classes (one per registered kind; parameters as in the class docstrings) ---
class Identity(Model):
    """Memory-less baseline: ridge on the current 12 torques (scaled to [-1, 1]). No parameters."""
    def __new__(cls, seed: int = 1, *, input_dim: int = 12) -> Identity: ...

class Lsm(Model):
    """The paper's Liquid State Machine (14 E + 4 I Izhikevich neurons, tsodyks synapses), NEST-exact.

    Main parameters: n_exc (14), n_inh (4), izh_a..izh_d, stim_interval_ms (60), stim_length_ms (50),
    readout_delay_ms (10), input_w_low/high (125/375 mV), liquid_weights, w_rel_std (0.7),
    indegree_*, state ("window_sum"), state_tau_ms (20); see ``Lsm.__doc__`` for the full table.
    """
    def __new__(cls, seed: int = 1, *, input_dim: int = 12, **params: Any) -> Lsm: ...

class Esn(Model):
    """Echo State Network (ReservoirPy's conventions).

    units (100), sr (0.9), lr (1.0), input_scaling (1.0), bias (1.0), rc_connectivity (0.1),
    input_connectivity (0.1), washout (100), include_input (False), storage ("auto").
    """
    def __new__(
        cls,
        seed: int = 1,
        *,
        input_dim: int = 12,
        units: int = ...,
        sr: float = ...,
        lr: float = ...,
        input_scaling: float = ...,
        bias: float = ...,
        rc_connectivity: float = ...,
        input_connectivity: float = ...,
        washout: int = ...,
        include_input: bool = ...,
        storage: str = ...,
    ) -> Esn: ...

class Maass(Model):
    """Maass, Natschläger & Markram (2002) liquid: a 15 × 3 × 3 column of 135 leaky
    integrate-and-fire neurons (NEST ``iaf_psc_exp``), 20 % inhibitory, distance-dependent
    connections C·exp(−(D/λ)²) with dynamic (Tsodyks–Markram) synapses, analog current input;
    NEST-exact.

    Main parameters: grid_x/grid_y/grid_z (15/3/3), frac_inh (0.2), lambda (2), c_ee/c_ei/c_ie/c_ii
    (0.3/0.2/0.4/0.1), a_* weights, u_*/d_*/f_* synapse constants, tau_m_ms (30), theta_mv (15),
    v_reset_mv (13.5); see ``Maass.__doc__`` for the full table.
    """
    def __new__(cls, seed: int = 1, *, input_dim: int = 12, **params: Any) -> Maass: ...

class Tdl(Model):
    """Tapped delay line: the current sample and the previous ``lags`` (5) samples."""
    def __new__(cls, seed: int = 1, *, input_dim: int = 12, lags: int = ...) -> Tdl: ...

class Nvar(Model):
    """Next-generation reservoir computing (ReservoirPy's NVAR): the current and ``delay`` − 1 past
    inputs ``strides`` apart, and their unique monomials of degree ``order``; no random weights."""
    def __new__(cls, seed: int = 1, *, input_dim: int = 12, delay: int = ..., order: int = ..., strides: int = ..., constant: bool = ...) -> Nvar: ...

class Gru(Model):
    """A GRU of ``hidden`` units trained end to end by truncated BPTT on each trial's training rows
    (candle, f32, Adam; docs/models.md §8), with the ridge readout on its hidden states. ``run`` and
    ``start`` step it with the weights it holds (the seed's initial ones); a trial of
    ``benchmark`` trains it on that trial's training rows first.

    hidden (50), epochs (30), patience (5), lr (0.01), window (10), batch (16), val_frac (0.2),
    clip (1.0), washout (5).
    """
    def __new__(
        cls,
        seed: int = 1,
        *,
        input_dim: int = 12,
        hidden: int = ...,
        epochs: int = ...,
        patience: int = ...,
        lr: float = ...,
        window: int = ...,
        batch: int = ...,
        val_frac: float = ...,
        clip: float = ...,
        washout: int = ...,
    ) -> Gru: ...

MODELS: Dict[str, type]

def kinds() -> List[Tuple[str, str, List[Tuple[str, str, str]]]]: ...

class Ridge:
    """Ridge readout with a bias column, W = (X̃ᵀX̃ + k·I)⁻¹ X̃ᵀY; k = `ridge` ≥ 0."""
    def __init__(self, ridge: float = 1e-3) -> None: ...
    def fit(self, states: ArrayLike, targets: ArrayLike) -> Ridge: ...
    def predict(self, states: ArrayLike) -> F64Array: ...
    @property
    def ridge(self) -> float: ...
    @property
    def weights(self) -> Optional[F64Array]: ...
    @property
    def solver(self) -> Optional[str]: ...

def metrics(target: ArrayLike, prediction: ArrayLike) -> Dict[str, Any]:
    """Leg-mean mse, std_pct, signed_std, r, and `legs` (FR, HR, FL, HL → the same four)."""

class _Runnable:
    def run(self, inputs: F64Array) -> ArrayLike: ...

def benchmark(
    model: Union[Model, _Runnable, Callable[[int], _Runnable]],
    dataset: Union[Dataset, Path],
    scenarios: Optional[Sequence[str]] = None,
    seeds: Optional[Sequence[int]] = None,
    *,
    ridge: Optional[float] = None,
    ridges: Optional[Sequence[float]] = None,
    train_frac: Optional[float] = None,
    val_frac: Optional[float] = None,
    selection_seeds: Optional[int] = None,
    fault_aware: bool = False,
    encoding: Union[str, Tuple[float, float], None] = None,
    washout: Optional[int] = None,
    name: Optional[str] = None,
) -> List[Record]:
    """The suite's protocol on `model`; one record per scenario × seed (ready for pandas.DataFrame)."""
