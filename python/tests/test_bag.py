"""ROS 2 bags (MCAP) in and out, checked with an independent writer and reader: the `mcap` and
`mcap-ros2-support` packages (PyPI), not resbench's own code (docs/deployment.md).

A committed dataset (the first 600 samples of datasets/realistic_flat_run1.csv, 30 s) is written
as a robot would record it: sensor_msgs/msg/JointState on /joint_states at 500 Hz whose stamps
jitter by up to ±1 ms, geometry_msgs/msg/WrenchStamped on /foot_force/<leg> at 1 kHz, every
signal the linear interpolation of the 50 ms samples at the message's stamp, the topics
interleaved in log-time order (log time = stamp + a transport delay), zstd chunks. The stated
errors of the import (docs/deployment.md §1), for a signal linear between samples:

* `--resample last`: the latest JointState of the window (T − 50 ms, T] is at most 3 ms before T
  (2 ms period, ±1 ms jitter), so a torque is within 0.06·|x_k − x_(k−1)| of the sample x_k; the
  1 kHz forces have a message at T itself, so a GRF is x_k to rounding;
* `--resample mean`: the window mean is the interpolation at the mean stamp, within 2 ms of
  T − 25 ms, so within 0.04·|x_k − x_(k−1)| (stated: 0.06) of the midpoint (x_(k−1) + x_k)/2: half a
  period late; and it equals, to rounding, the mean this test computes from its own messages.
"""

import json
import re
import subprocess

import numpy as np
import pytest

from conftest import REPO, SYNTHETIC

# Not importorskip: CI installs them (.ci/run), and a missing writer must fail, not skip.
import mcap_ros2.writer as mcap_ros2_writer
from mcap_ros2.reader import read_ros2_messages

DATASET = REPO / "datasets" / "realistic_flat_run1.csv"
LEGS = ["FR", "HR", "FL", "HL"]
JOINTS = [f"{leg}_{j}" for leg in LEGS for j in ("h1", "h2", "k")]
P_NS = 50_000_000
BASE_NS = 1_700_000_000 * 10**9  # bag time of the dataset's t = 0 (a multiple of 50 ms)

TIME = "int32 sec\nuint32 nanosec\n"
HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n"
SEP = "=" * 80
JOINT_STATE = (
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"
    f"{SEP}\nMSG: std_msgs/Header\n{HEADER}{SEP}\nMSG: builtin_interfaces/Time\n{TIME}"
)
WRENCH_STAMPED = (
    "std_msgs/Header header\ngeometry_msgs/Wrench wrench\n"
    f"{SEP}\nMSG: std_msgs/Header\n{HEADER}{SEP}\nMSG: builtin_interfaces/Time\n{TIME}"
    f"{SEP}\nMSG: geometry_msgs/Wrench\ngeometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque\n"
    f"{SEP}\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
)
FLOAT64 = "float64 data\n"


def load(n):
    raw = np.genfromtxt(DATASET, delimiter=",", names=True, max_rows=n)
    tau = np.column_stack([raw[f"tau_{j}"] for j in JOINTS])
    grf = np.column_stack([raw[f"grf_{leg}"] for leg in LEGS])
    return raw["t_s"], tau, grf


def stamp(ns):
    return {"sec": int(ns // 10**9), "nanosec": int(ns % 10**9)}


def robot_messages(n, seed=1, names=JOINTS):
    """(log_time, topic, kind, stamp_ns, payload) for n dataset samples at robot rates, log-time order."""
    _, tau, grf = load(n)
    knots = np.arange(n, dtype=np.float64) * P_NS  # the dataset's sample times, ns after BASE_NS
    end = (n - 1) * P_NS
    rng = np.random.default_rng(seed)
    msgs = []
    js = np.arange(0, end + 1, 2_000_000, dtype=np.int64)
    js = js + rng.integers(-1_000_000, 1_000_001, size=js.size)
    assert np.all(np.diff(js) > 0)
    efforts = np.column_stack([np.interp(js.astype(np.float64), knots, tau[:, c]) for c in range(12)])
    for s, e in zip(js, efforts):
        msgs.append((BASE_NS + s + 200_000, "/joint_states", "js", BASE_NS + s, e))
    ff = np.arange(0, end + 1, 1_000_000, dtype=np.int64)
    for leg in range(4):
        f = np.interp(ff.astype(np.float64), knots, grf[:, leg])
        for s, v in zip(ff, f):
            msgs.append((BASE_NS + s + 100_000 + 10_000 * leg, f"/foot_force/{LEGS[leg]}", "ff", BASE_NS + s, v))
    msgs.sort(key=lambda m: m[0])
    return msgs


def write_bag(path, msgs, names=JOINTS, wrong_type=None):
    with open(path, "wb") as f:
        w = mcap_ros2_writer.Writer(f)
        js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        ws = w.register_msgdef("geometry_msgs/msg/WrenchStamped", WRENCH_STAMPED)
        fl = w.register_msgdef("std_msgs/msg/Float64", FLOAT64)
        for log, topic, kind, s, v in msgs:
            if kind == "js":
                m = {"header": {"stamp": stamp(s), "frame_id": "base"}, "name": list(names), "position": [0.0] * 12, "velocity": [], "effort": [float(x) for x in v]}
                w.write_message(topic, js, m, log_time=int(log), publish_time=int(s))
            elif topic == wrong_type:
                w.write_message(topic, fl, {"data": float(v)}, log_time=int(log), publish_time=int(s))
            else:
                m = {"header": {"stamp": stamp(s), "frame_id": topic[-2:] + "_foot"}, "wrench": {"force": {"x": 0.0, "y": 0.0, "z": float(v)}, "torque": {"x": 0.0, "y": 0.0, "z": 0.0}}}
                w.write_message(topic, ws, m, log_time=int(log), publish_time=int(s))
        w.finish()
    return path


def run(resbench_bin, *args):
    return subprocess.run([str(resbench_bin), *map(str, args)], capture_output=True, text=True)


def ok(p):
    assert p.returncode == 0, p.stderr
    return p


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


@pytest.fixture(scope="module")
def robot_bag(tmp_path_factory):
    d = tmp_path_factory.mktemp("bag")
    msgs = robot_messages(600)
    return write_bag(d / "run.mcap", msgs), msgs


def aligned(imported_csv):
    """The imported rows, the dataset sample index of each (from the sidecar's origin), the sidecar."""
    side = json.loads(imported_csv.with_suffix(".json").read_text())
    k0 = (side["time_origin_ns"] - BASE_NS) // P_NS
    assert (side["time_origin_ns"] - BASE_NS) % P_NS == 0
    d = read_csv(imported_csv)
    return d, k0 + np.rint(d["t_s"] / 0.05).astype(int), side


def test_import_last_matches_the_dataset_within_the_stated_error(tmp_path, resbench_bin, robot_bag):
    bag, _ = robot_bag
    out = tmp_path / "last.csv"
    p = ok(run(resbench_bin, "import", bag, "--out", out, "--resample", "last"))
    assert "messages/s" in p.stdout and p.stderr == "", p.stderr
    d, k, side = aligned(out)
    t, tau, grf = load(600)
    # the first and last window of each topic may be partial: 1–2 samples at each end are left out
    assert 595 <= len(d) <= 598 and 1 <= k[0] <= 2 and k[-1] >= 597
    assert np.allclose(d["t_s"] + k[0] * 0.05, t[k], atol=1e-9)
    step = np.abs(tau[k] - tau[k - 1])
    got = np.column_stack([d[f"tau_{j}"] for j in JOINTS])
    assert np.all(np.abs(got - tau[k]) <= 0.06 * step + 1e-12)
    assert np.abs(got - tau[k]).max() > 0  # the jitter is really there
    g = np.column_stack([d[f"grf_{leg}"] for leg in LEGS])
    assert np.allclose(g, grf[k], rtol=1e-12, atol=1e-12)
    # per-window message counts: 25 ± 1 JointStates, 50 forces per leg
    assert 24 <= d["msgs_torque"].min() and d["msgs_torque"].max() <= 26
    assert np.all(d["msgs_grf_FR"] == 50)
    assert side["resample"] == "last" and side["stamps"] == "header" and side["sample_period_s"] == 0.05
    assert side["topics"]["/joint_states"]["type"] == "sensor_msgs/msg/JointState"
    assert side["topics"]["/foot_force/HL"]["messages_per_window"]["median"] == 50
    assert side["time_irregularities"]["gaps"] == 0 and side["bag"]["unreadable_chunks"] == []
    assert side["mapping"]["torque"]["names"] == JOINTS


def test_import_mean_is_the_window_mean_of_the_messages(tmp_path, resbench_bin, robot_bag):
    bag, msgs = robot_bag
    out = tmp_path / "mean.csv"
    ok(run(resbench_bin, "import", bag, "--out", out))
    d, k, side = aligned(out)
    assert side["resample"] == "mean"
    _, tau, grf = load(600)
    got = np.column_stack([d[f"tau_{j}"] for j in JOINTS])
    # the mean this test computes from the messages it wrote, window (T − P, T] by header stamp
    js = [(s - BASE_NS, v) for _, topic, kind, s, v in msgs if kind == "js"]
    stamps = np.array([s for s, _ in js])
    values = np.array([v for _, v in js])
    for r in range(0, len(d), 37):
        T = k[r] * P_NS
        sel = (stamps > T - P_NS) & (stamps <= T)
        assert sel.sum() == d["msgs_torque"][r]
        assert np.allclose(got[r], values[sel].mean(axis=0), rtol=1e-12, atol=1e-12)
    # and the stated error: within 0.06·|Δx| of the midpoint of the two samples
    mid = 0.5 * (tau[k] + tau[k - 1])
    assert np.all(np.abs(got - mid) <= 0.06 * np.abs(tau[k] - tau[k - 1]) + 1e-12)
    g = np.column_stack([d[f"grf_{leg}"] for leg in LEGS])
    assert np.all(np.abs(g - 0.5 * (grf[k] + grf[k - 1])) <= 0.06 * np.abs(grf[k] - grf[k - 1]) + 1e-9)


def test_estimate_bag_reads_back_with_the_input_stamps_and_values(tmp_path, resbench_bin, robot_bag):
    bag, _ = robot_bag
    ds = tmp_path / "run.csv"
    ok(run(resbench_bin, "import", bag, "--out", ds))
    est = tmp_path / "est.json"
    ok(run(resbench_bin, "train", "--dataset", ds, "--model", "esn", "--set", "units=30", "--out", est))
    out_bag = tmp_path / "est.mcap"
    p = ok(run(resbench_bin, "estimate", "--estimator", est, "--bag", bag, "--out", out_bag))
    assert "wrote 597" in p.stderr or "wrote 596" in p.stderr or "wrote 598" in p.stderr or "wrote 595" in p.stderr, p.stderr
    assert "warning" not in p.stderr, p.stderr
    rows = np.genfromtxt(p.stdout.splitlines(), delimiter=",", names=True)
    side = json.loads(ds.with_suffix(".json").read_text())
    want_stamps = side["time_origin_ns"] + np.arange(len(rows)) * P_NS
    got = {}
    for m in read_ros2_messages(str(out_bag)):
        got.setdefault(m.channel.topic, []).append(m)
    assert sorted(got) == sorted([f"/grf_estimate/{l}" for l in LEGS] + [f"/grf_estimate/contact/{l}" for l in LEGS])
    for leg in LEGS:
        f = got[f"/grf_estimate/{leg}"]
        assert f[0].schema.name == "geometry_msgs/msg/WrenchStamped"
        assert len(f) == len(rows)
        s = np.array([m.ros_msg.header.stamp.sec * 10**9 + m.ros_msg.header.stamp.nanosec for m in f])
        assert np.array_equal(s, want_stamps)
        assert np.array_equal(np.array([m.log_time_ns for m in f]), want_stamps)
        assert np.array_equal(np.array([m.ros_msg.wrench.force.z for m in f]), rows[f"grf_{leg}"])
        assert f[0].ros_msg.header.frame_id == f"{leg}_foot"
        c = got[f"/grf_estimate/contact/{leg}"]
        assert c[0].schema.name == "std_msgs/msg/Bool"
        assert np.array_equal(np.array([m.ros_msg.data for m in c], dtype=float), rows[f"contact_{leg}"])
    # the same estimates from the imported CSV, stamped from its sidecar's origin
    out2 = tmp_path / "est2.mcap"
    p2 = ok(run(resbench_bin, "estimate", "--estimator", est, "--input", ds, "--out", out2))
    assert p2.stdout == p.stdout
    f2 = [m for m in read_ros2_messages(str(out2), topics=["/grf_estimate/FR"])]
    assert [m.log_time_ns for m in f2] == list(want_stamps)


def short_bag(tmp_path, name, n=120, drop=None, swap=None, names=JOINTS, wrong_type=None):
    msgs = robot_messages(n, seed=2)
    if drop is not None:
        a, b = drop
        msgs = [m for m in msgs if not (BASE_NS + a <= m[3] < BASE_NS + b)]
    if swap is not None:
        js = [i for i, m in enumerate(msgs) if m[2] == "js"]
        i, j = js[swap], js[swap + 1]
        msgs[i], msgs[j] = msgs[j], msgs[i]
    return write_bag(tmp_path / f"{name}.mcap", msgs, names=names, wrong_type=wrong_type)


def test_a_dropped_second_is_a_counted_gap_never_filled(tmp_path, resbench_bin):
    base = short_bag(tmp_path, "base")
    ok(run(resbench_bin, "import", base, "--out", tmp_path / "base.csv"))
    gap = short_bag(tmp_path, "gap", drop=(2_000_000_000, 3_000_000_000))
    out = tmp_path / "gap.csv"
    p = ok(run(resbench_bin, "import", gap, "--out", out))
    assert "gap: topic /joint_states has no message between 1700000001.9" in p.stderr, p.stderr
    assert "topic /foot_force/FR has no message between 1700000001.999000000 s and 1700000003.000000000 s (1.001 s apart)" in p.stderr
    assert "the 20 samples from bag time 1700000002.050000000 s to 1700000003.000000000 s" in p.stderr
    assert "1 gap (20 samples missing)" in p.stderr
    d, k, side = aligned(out)
    b, kb, _ = aligned(tmp_path / "base.csv")
    assert len(d) == len(b) - 20 and not np.any((k >= 41) & (k <= 60))
    keep = ~((kb >= 41) & (kb <= 60))
    assert np.array_equal(d["tau_FR_h1"], b["tau_FR_h1"][keep])
    assert side["time_irregularities"]["gaps"] == 1 and side["time_irregularities"]["missing"] == 20
    p = run(resbench_bin, "import", gap, "--out", tmp_path / "x.csv", "--on-gap", "error")
    assert p.returncode == 1 and "gap: topic /joint_states" in p.stderr and "--on-gap error" in p.stderr, p.stderr
    assert not (tmp_path / "x.csv").exists()
    # estimate on that bag notices the jump in the rows' times by the stream's own rule
    est = tmp_path / "e.json"
    ok(run(resbench_bin, "train", "--dataset", SYNTHETIC, "--model", "esn", "--set", "units=20", "--out", est))
    p = ok(run(resbench_bin, "estimate", "--estimator", est, "--bag", gap, "--out", tmp_path / "e.mcap"))
    assert "gap: topic /joint_states" in p.stderr, p.stderr  # the import's report
    t_next = (61 - k[0]) * 0.05
    stream = f"sample {int(np.sum(k <= 40)) + 1} (bag time 1700000003.050000000 s): gap: t_s = {t_next:g} s is 1.05 s after the previous"
    assert stream in p.stderr and "(1 s late; 20 samples missing at the 0.05 s period)" in p.stderr, p.stderr
    assert "1 irregular sample time: 1 gap (20 samples missing), 0 repeats, 0 step backs (--on-gap warn)" in p.stderr


def test_a_reordered_message_is_a_counted_step_back_placed_by_its_stamp(tmp_path, resbench_bin):
    base = short_bag(tmp_path, "base")
    ok(run(resbench_bin, "import", base, "--out", tmp_path / "base.csv"))
    bad = short_bag(tmp_path, "swap", swap=1000)
    p = ok(run(resbench_bin, "import", bad, "--out", tmp_path / "swap.csv"))
    assert re.search(r"step back: topic /joint_states: a message stamped 170000000[12]\.\d{9} s comes after one stamped 170000000[12]\.\d{9} s \(0\.00\d+ s later\); it is placed by its stamp", p.stderr), p.stderr
    assert "1 step back" in p.stderr
    a, b = read_csv(tmp_path / "swap.csv"), read_csv(tmp_path / "base.csv")
    assert np.array_equal(a["tau_HL_k"], b["tau_HL_k"]) and np.array_equal(a["grf_FL"], b["grf_FL"])
    side = json.loads((tmp_path / "swap.json").read_text())
    assert side["time_irregularities"]["step_backs"] == 1
    p = run(resbench_bin, "import", bad, "--out", tmp_path / "x.csv", "--on-gap", "error")
    assert p.returncode == 1 and "step back: topic /joint_states" in p.stderr, p.stderr


def test_a_missing_joint_is_an_error_naming_it_and_a_mapping_fixes_it(tmp_path, resbench_bin):
    names = [("FL_knee" if j == "FL_k" else j) for j in JOINTS]
    bad = short_bag(tmp_path, "joint", names=names)
    p = run(resbench_bin, "import", bad, "--out", tmp_path / "x.csv")
    assert p.returncode == 1, p.stderr
    assert "topic /joint_states at log time 1700000000." in p.stderr and "joint `FL_k` (schema joint FL_k) is missing" in p.stderr
    assert "FL_knee" in p.stderr and "[torque.joints]" in p.stderr
    m = tmp_path / "map.toml"
    m.write_text('[torque.joints]\nFL_k = "FL_knee"\n')
    ok(run(resbench_bin, "import", bad, "--out", tmp_path / "y.csv", "--map", m))
    m.write_text('[torque.joints]\nFL_kk = "FL_knee"\n')
    p = run(resbench_bin, "import", bad, "--out", tmp_path / "y.csv", "--map", m)
    assert p.returncode == 1 and "key `torque.joints.FL_kk`" in p.stderr, p.stderr


def test_a_wrong_message_type_is_an_error_naming_topic_and_type(tmp_path, resbench_bin):
    bad = short_bag(tmp_path, "type", n=40, wrong_type="/foot_force/HL")
    p = run(resbench_bin, "import", bad, "--out", tmp_path / "x.csv")
    assert p.returncode == 1, p.stderr
    assert "topic /foot_force/HL has message type `std_msgs/msg/Float64`; expected geometry_msgs/msg/WrenchStamped" in p.stderr, p.stderr
    # a missing topic names the topics the bag has
    m = tmp_path / "map.toml"
    m.write_text('[torque]\ntopic = "/joint_state"\n')
    p = run(resbench_bin, "import", bad, "--out", tmp_path / "x.csv", "--map", m)
    assert p.returncode == 1 and "topic /joint_state is not in the bag; it has" in p.stderr and "/joint_states (sensor_msgs/msg/JointState)" in p.stderr, p.stderr
