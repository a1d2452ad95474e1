"""Tests of the foresight Python module against the foresight command.

Run by ctest (Python.module) with PYTHONPATH holding the built module and FORESIGHT_CLI naming
the command; by hand:
    PYTHONPATH=build/python FORESIGHT_CLI=build/foresight python3 -m pytest tests/python
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import threading

import numpy as np
import pytest
import yaml

import foresight

CLI = os.environ.get("FORESIGHT_CLI", "build/foresight")
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLE = os.path.join(REPO, "data", "sample")
LONG_RUN = os.path.join(SAMPLE, "long", "fault_at_60s_a.tracking.csv")
REPEATS = [os.path.join(SAMPLE, "repeats", "healthy_%02d" % i) for i in range(5)]
# The command takes degrees and converts them as the library does: DEG * pi / 180.
START_CLI = "0.2,-0.2,45"
START = (0.2, -0.2, 45 * math.pi / 180)


def run_cli(*args, check=True):
    """The command's result: (exit status, stdout, stderr)."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError("%s failed: %s" % (" ".join(args), done.stderr))
    return done.returncode, done.stdout, done.stderr


def cli_message(*args):
    """The one-line message the command prints for bad input, without its prefix."""
    status, _, err = run_cli(*args, check=False)
    assert status == 2, err
    line = err.strip()
    assert line.startswith("foresight: ") and "\n" not in line, err
    return line[len("foresight: "):]


def read_csv(path):
    """A CSV file's columns by name, as float arrays (empty cells: NaN)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(v) if v else math.nan for v in line.strip().split(",")] for line in f]
    table = np.array(rows)
    return {name: table[:, k] for k, name in enumerate(header)}


def assert_value_errors(cases):
    """Each (call, start) of `cases`: the call raises ValueError, its message beginning `start`."""
    for call, start in cases:
        with pytest.raises(ValueError) as caught:
            call()
        assert str(caught.value).startswith(start), (start, str(caught.value))


@pytest.fixture(scope="module")
def minimal():
    return foresight.Scene()


@pytest.mark.parametrize("fidelity,samples", [("minimal", 50), ("raycast", 8)])
def test_predict_is_the_commands_bits(tmp_path, fidelity, samples):
    out = tmp_path / "endpoints.csv"
    _, text, _ = run_cli("predict", "--pose", START_CLI, "--horizon", "4", "--samples",
                         str(samples), "--seed", "7", "--fidelity", fidelity, "--json",
                         "--out", str(out))
    cli = json.loads(text)
    p = foresight.Scene(fidelity=fidelity).predict(START, horizon_s=4.0, samples=samples, seed=7)
    assert p["endpoints"].shape == (samples, 3)
    csv = read_csv(out)
    expected = np.column_stack([csv["x_m"], csv["y_m"], csv["theta_rad"]])
    assert np.array_equal(p["endpoints"], expected)
    assert p["mean_m"].tolist() == cli["mean_m"]
    assert p["cov_m2"].tolist() == cli["cov_m2"]
    assert p["mean_theta_rad"] == cli["mean_theta_rad"]
    assert p["horizon_s"] == cli["horizon_s"]


def test_module_level_predict_and_simulate_are_the_contracts_calls(tmp_path):
    # ../shared/spec/cli.md: foresight.predict(pose=, horizon_s=, samples=, seed=) is the
    # command's result for the same seed, on the shipped robot, arena and calibration.
    _, text, _ = run_cli("predict", "--pose", START_CLI, "--horizon", "3", "--samples", "30",
                         "--seed", "5", "--json")
    cli = json.loads(text)
    p = foresight.predict(pose=START, horizon_s=3.0, samples=30, seed=5)
    assert p["endpoints"].shape == (30, 3)
    assert p["mean_m"].tolist() == cli["mean_m"]
    assert p["cov_m2"].tolist() == cli["cov_m2"]
    r = foresight.predict(pose=START, horizon_s=3.0, samples=4, seed=5, fidelity="raycast")
    assert np.array_equal(r["endpoints"], foresight.Scene(fidelity="raycast").predict(
        START, horizon_s=3.0, samples=4, seed=5)["endpoints"])
    _, text, _ = run_cli("simulate", "--pose", START_CLI, "--duration", "2", "--seed", "4",
                         "--json")
    s = foresight.simulate(pose=START, duration_s=2.0, seed=4)
    assert s["pose"][-1].tolist() == json.loads(text)["final_pose"]
    with pytest.raises(ValueError, match="^samples"):
        foresight.predict(pose=START, samples=0)


def test_predict_does_not_depend_on_threads_and_seeds_differ(minimal):
    one = minimal.predict(START, horizon_s=3.0, samples=40, seed=11, threads=1)
    two = minimal.predict(START, horizon_s=3.0, samples=40, seed=11, threads=2)
    other = minimal.predict(START, horizon_s=3.0, samples=40, seed=12, threads=2)
    assert np.array_equal(one["endpoints"], two["endpoints"])
    assert not np.array_equal(one["endpoints"], other["endpoints"])


def test_predict_takes_start_sigma_and_fault_as_the_command_does(tmp_path, minimal):
    out = tmp_path / "endpoints.csv"
    run_cli("predict", "--pose", START_CLI, "--horizon", "5", "--samples", "20", "--seed", "3",
            "--start-sigma", "0.002,1.5", "--fault", "left=0.8", "--out", str(out))
    p = minimal.predict(START, horizon_s=5.0, samples=20, seed=3,
                        start_sigma=(0.002, 1.5 * math.pi / 180), fault="left=0.8")
    csv = read_csv(out)
    assert np.array_equal(p["endpoints"], np.column_stack([csv["x_m"], csv["y_m"],
                                                           csv["theta_rad"]]))
    healthy = minimal.predict(START, horizon_s=5.0, samples=20, seed=3)
    assert not np.array_equal(p["endpoints"], healthy["endpoints"])


def test_fault_takes_the_commands_texts_with_onsets_and_a_list_of_them(tmp_path, minimal):
    out = tmp_path / "endpoints.csv"
    run_cli("predict", "--pose", START_CLI, "--horizon", "5", "--samples", "8", "--seed", "3",
            "--fault", "left=0.85@52", "--fault", "ir3=dead@51", "--t0", "50", "--out", str(out))
    listed = minimal.predict(START, horizon_s=5.0, samples=8, seed=3, t0_s=50.0,
                             fault=["left=0.85@52", "ir3=dead@51"])
    joined = minimal.predict(START, horizon_s=5.0, samples=8, seed=3, t0_s=50.0,
                             fault="left=0.85@52,ir3=dead@51")
    csv = read_csv(out)
    assert np.array_equal(listed["endpoints"], np.column_stack([csv["x_m"], csv["y_m"],
                                                                csv["theta_rad"]]))
    assert np.array_equal(listed["endpoints"], joined["endpoints"])
    # Before its onset a fault changes nothing.
    later = minimal.predict(START, horizon_s=5.0, samples=8, seed=3, fault="left=0.5@5")
    healthy = minimal.predict(START, horizon_s=5.0, samples=8, seed=3)
    assert np.array_equal(later["endpoints"], healthy["endpoints"])
    trace = minimal.simulate(START, duration_s=3.0, fault=["ir2=stuck@1", "right=stuck@2"])
    assert (trace["ir"][100:, 2] == trace["ir"][99, 2]).all()


def test_simulate_is_the_commands_rollout(tmp_path, minimal):
    out = tmp_path / "trace.csv"
    _, text, _ = run_cli("simulate", "--pose", START_CLI, "--duration", "6", "--seed", "5",
                         "--json", "--out", str(out))
    cli = json.loads(text)
    trace = minimal.simulate(START, duration_s=6.0, seed=5)
    assert trace["pose"].shape == (601, 3) and trace["ir"].shape == (600, 8)
    assert trace["command_steps_s"].shape == (600, 2)
    assert trace["pose"][-1].tolist() == cli["final_pose"]
    csv = read_csv(out)  # the trace CSV holds 10 significant digits
    assert np.allclose(trace["t_s"], csv["t_s"], rtol=0, atol=1e-9)
    assert np.allclose(trace["pose"][:, 0], csv["x_m"], rtol=1e-9, atol=0)
    ir = np.column_stack([csv["ir%d" % k] for k in range(8)])[1:]
    assert np.array_equal(trace["ir"], ir.astype(int))
    commands = np.column_stack([csv["left_steps_s"], csv["right_steps_s"]])[1:]
    assert np.array_equal(trace["command_steps_s"], commands.astype(int))


SWARM_CLI = ["--pose", START_CLI, "--pose", "-0.2,0.2,-135"]
SWARM = np.array([START, (-0.2, 0.2, -135 * math.pi / 180)])


def read_robot_csv(path):
    """A CSV whose first column is `robot` (epuck1, ...): {robot: {column: float array}}."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        assert header[0] == "robot", header
        rows = {}
        for line in f:
            cells = line.strip().split(",")
            rows.setdefault(cells[0], []).append([float(v) if v else math.nan for v in cells[1:]])
    return {robot: {name: np.array(table)[:, k] for k, name in enumerate(header[1:])}
            for robot, table in rows.items()}


def test_a_pose_array_of_one_row_is_a_swarm_of_one_robot_alone(minimal):
    alone = minimal.predict(START, horizon_s=2.0, samples=12, seed=3)
    one = minimal.predict(np.array([START]), horizon_s=2.0, samples=12, seed=3)
    assert one["endpoints"].shape == (12, 1, 3)
    assert one["mean_m"].shape == (1, 2) and one["cov_m2"].shape == (1, 2, 2)
    assert one["mean_theta_rad"].shape == (1,)
    assert np.array_equal(one["endpoints"][:, 0, :], alone["endpoints"])
    assert np.array_equal(one["mean_m"][0], alone["mean_m"])
    assert np.array_equal(one["cov_m2"][0], alone["cov_m2"])
    traces = minimal.simulate([START], duration_s=1.0, seed=2)
    trace = minimal.simulate(START, duration_s=1.0, seed=2)
    assert isinstance(traces, list) and len(traces) == 1
    for name in ("t_s", "pose", "ir", "command_steps_s"):
        assert np.array_equal(traces[0][name], trace[name]), name


def test_a_swarm_is_the_commands_swarm_with_a_robot_axis(tmp_path, minimal):
    out = tmp_path / "endpoints.csv"
    _, text, _ = run_cli("predict", *SWARM_CLI, "--horizon", "3", "--samples", "8", "--seed",
                         "6", "--json", "--out", str(out))
    cli = json.loads(text)
    p = minimal.predict(SWARM, horizon_s=3.0, samples=8, seed=6)
    assert p["endpoints"].shape == (8, 2, 3)
    assert p["mean_m"].shape == (2, 2) and p["cov_m2"].shape == (2, 2, 2)
    csv = read_robot_csv(out)
    for j, robot in enumerate(cli["robots"]):
        c = csv[robot["robot"]]
        assert np.array_equal(p["endpoints"][:, j, :],
                              np.column_stack([c["x_m"], c["y_m"], c["theta_rad"]]))
        assert p["mean_m"][j].tolist() == robot["mean_m"]
        assert p["cov_m2"][j].tolist() == robot["cov_m2"]
        assert p["mean_theta_rad"][j] == robot["mean_theta_rad"]
    assert p["mean_m"][0].tolist() == cli["mean_m"]

    trace_out = tmp_path / "trace.csv"
    _, text, _ = run_cli("simulate", *SWARM_CLI, "--duration", "2", "--seed", "5", "--json",
                         "--fault", "epuck2:left=0.5", "--out", str(trace_out))
    cli = json.loads(text)
    traces = minimal.simulate(SWARM, duration_s=2.0, seed=5, fault="epuck2:left=0.5")
    assert len(traces) == 2
    csv = read_robot_csv(trace_out)
    for j, trace in enumerate(traces):
        assert trace["pose"].shape == (201, 3) and trace["ir"].shape == (200, 8)
        assert np.array_equal(trace["pose"][0], SWARM[j])
        assert trace["pose"][-1].tolist() == cli["robots"][j]["final_pose"]
        c = csv["epuck%d" % (j + 1)]
        assert np.allclose(trace["pose"][:, 1], c["y_m"], rtol=1e-9, atol=1e-12)
        commands = np.column_stack([c["left_steps_s"], c["right_steps_s"]])[1:]
        assert np.array_equal(trace["command_steps_s"], commands.astype(int))


def test_a_swarms_bad_input_names_the_argument(minimal):
    with pytest.raises(ValueError, match="^fault: 'epuck3:left=0.9' names epuck3"):
        minimal.predict(SWARM, samples=2, fault="epuck3:left=0.9")
    with pytest.raises(ValueError, match="^fault: 'epuck2:left=0.9' names epuck2"):
        minimal.simulate(START, fault="epuck2:left=0.9")
    with pytest.raises(ValueError, match=r"^pose: .*shape \(R, 3\), got shape \(2, 2\)"):
        minimal.predict([[0.0, 0.0], [0.2, 0.0]])
    with pytest.raises(ValueError, match=r"^pose: .*got shape \(0, 3\)"):
        minimal.simulate(np.zeros((0, 3)))


def test_a_swarms_start_is_refused_naming_pose_and_the_robot(minimal):
    with pytest.raises(ValueError, match="^pose: robot 1 at .* overlap"):
        minimal.predict([START, (0.21, -0.2, 0.0)], samples=2)
    with pytest.raises(ValueError, match="^pose: robot 2: start pose .* outside the arena"):
        minimal.simulate([START, (0.5, 0.0, 0.0)])


DETECT_COLUMNS = ["t0_s", "t1_s", "start_x_m", "start_y_m", "start_theta_rad", "predicted_x_m",
                  "predicted_y_m", "cov_xx_m2", "cov_xy_m2", "cov_yy_m2", "observed_x_m",
                  "observed_y_m", "distance_m", "smoothed_m", "mahalanobis", "p_value",
                  "surprise", "log_score", "energy_score_m", "score"]


def assert_windows_equal(a, b, columns=DETECT_COLUMNS):
    for name in columns:
        assert np.array_equal(a[name], b[name], equal_nan=True), name
    assert np.array_equal(a["fault"], b["fault"])
    assert np.array_equal(a["skipped"], b["skipped"])


def test_detect_is_the_commands_windows(tmp_path, minimal):
    out = tmp_path / "windows.csv"
    _, text, _ = run_cli("detect", "--tracking", LONG_RUN, "--samples", "20", "--period", "5",
                         "--seed", "9", "--json", "--out", str(out))
    cli = json.loads(text)
    w = minimal.detect(LONG_RUN, samples=20, period_s=5.0, seed=9)
    csv = read_csv(out)
    csv["fault"] = csv["fault"] == 1
    csv["skipped"] = csv["skipped"] == 1
    # Every column of the command's CSV is an array of the module's, with its values (both are
    # made from the library's one table of a window's fields).
    columns = list(csv.keys())
    assert set(DETECT_COLUMNS) < set(columns)
    assert_windows_equal(w, csv, columns)
    assert w["first_alarm_s"] == cli["first_alarm_s"]
    assert w["threshold"] == cli["threshold"]
    assert w["fault"].any()  # the run's fault (60 s) is found


def test_detect_over_arrays_is_detect_over_the_file(tmp_path, minimal):
    poses_csv = tmp_path / "poses.csv"
    run_cli("track", "--tracking", LONG_RUN, "--body", "epuck", "--out", str(poses_csv))
    table = np.loadtxt(poses_csv, delimiter=",", skiprows=1)
    from_arrays = minimal.detect(t_s=table[:, 0], poses=table[:, 1:], samples=20, seed=4,
                                 endpoints=True)
    from_file = minimal.detect(str(poses_csv), samples=20, seed=4)
    assert_windows_equal(from_arrays, from_file)
    assert from_arrays["endpoints"].shape == (len(from_arrays["t0_s"]), 20, 3)


def test_detect_swarm_is_the_commands_swarm_windows(tmp_path, minimal):
    # The sample run as a swarm of its one robot (robot 0 of a swarm draws the streams of a
    # robot alone), with each neighbour model: per body the dict of detect, with its values.
    for neighbours in ("replayed", "simulated"):
        _, text, _ = run_cli("detect", "--tracking", LONG_RUN, "--swarm", "--body", "epuck",
                             "--neighbours", neighbours, "--samples", "20", "--period", "10",
                             "--seed", "9", "--json")
        cli = json.loads(text)
        swarm = minimal.detect_swarm(LONG_RUN, bodies=["epuck"], neighbours=neighbours,
                                     samples=20, period_s=10.0, seed=9, endpoints=True)
        assert list(swarm) == ["epuck"]
        w = swarm["epuck"]
        body = cli["bodies"][0]
        assert body["body"] == "epuck"
        assert w["first_alarm_s"] == body["first_alarm_s"]
        assert w["threshold"] == cli["threshold"]
        for name in ("t0_s", "t1_s", "distance_m", "mahalanobis", "p_value", "surprise"):
            assert w[name].tolist() == [x[name] for x in body["windows"]], (neighbours, name)
        assert w["fault"].tolist() == [x["fault"] for x in body["windows"]]
        assert w["endpoints"].shape == (len(w["t0_s"]), 20, 3)
        assert w["fault"].any()  # the run's fault (60 s) is found
        # A swarm of one is the robot alone.
        assert_windows_equal(w, minimal.detect(LONG_RUN, samples=20, period_s=10.0, seed=9))


def test_detect_swarm_refuses_bad_bodies_and_neighbours(minimal):
    cases = [
        (lambda: minimal.detect_swarm(LONG_RUN, bodies=[]), "bodies: a swarm needs"),
        (lambda: minimal.detect_swarm(LONG_RUN, bodies="epuck"), "bodies: expected a list"),
        (lambda: minimal.detect_swarm(LONG_RUN, bodies=["epuck", 3]), "bodies: expected a list"),
        (lambda: minimal.detect_swarm(LONG_RUN, bodies=["epuck", "epuck"]),
         "bodies: 'epuck' is named twice"),
        (lambda: minimal.detect_swarm(LONG_RUN, bodies=["epuck"], neighbours="none"),
         "neighbours:"),
        (lambda: minimal.detect_swarm(LONG_RUN, bodies=["epuck"], samples=0), "samples:"),
        (lambda: minimal.detect_swarm(None, bodies=["epuck"]), "tracking:"),
    ]
    assert_value_errors(cases)


def test_calibrate_ir_returns_the_commands_calibration(tmp_path):
    out = tmp_path / "ir.yaml"
    sweep = os.path.join(SAMPLE, "ir_sweep.csv")
    run_cli("calibrate", "ir", "--sweep", sweep, "--model", "lookup", "--out", str(out))
    with open(out) as f:
        cli = yaml.safe_load(f)
    got = foresight.calibrate_ir(sweep, model="lookup")
    assert got.pop("produced_by").startswith(cli.pop("produced_by").split(" && ")[0])
    assert got == cli


def test_calibrate_motion_returns_the_commands_calibration(tmp_path):
    out = tmp_path / "motion.yaml"
    tracking = [r + ".tracking.csv" for r in REPEATS]
    onboard = [r + ".onboard.csv" for r in REPEATS]
    run_cli("calibrate", "motion", "--tracking", *tracking, "--onboard", *onboard, "--out",
            str(out))
    with open(out) as f:
        cli = yaml.safe_load(f)
    got = foresight.calibrate_motion(tracking, onboard)
    got.pop("produced_by"), cli.pop("produced_by")
    assert got == cli
    # The dict is a calibration: written as YAML it loads as a scene's calibration.
    written = tmp_path / "written.yaml"
    written.write_text(yaml.safe_dump(got))
    assert foresight.Scene(calibration=str(written)).calibration == str(written)


def test_calibrate_spread_returns_the_commands_calibration(tmp_path):
    out = tmp_path / "spread.yaml"
    repeats = [r + ".tracking.csv" for r in REPEATS]
    manifest = tmp_path / "runs.csv"
    manifest.write_text("file,fault_onset_s\n%s,60\n" % LONG_RUN)
    repeat_flags = [flag for r in repeats for flag in ("--repeats", r)]
    run_cli("calibrate", "spread", "--runs", str(manifest), *repeat_flags,
            "--samples", "3", "--periods", "5,10", "--seed", "2", "--tail-dof", "1.5", "--out",
            str(out))
    with open(out) as f:
        cli = yaml.safe_load(f)
    got = foresight.calibrate_spread(str(manifest), repeats, samples=3, periods_s=[5, 10], seed=2,
                                     tail_dof=1.5)
    got.pop("produced_by"), cli.pop("produced_by")
    assert got == cli
    process = got["spread"]["fidelities"]["minimal"]
    assert process["tail_dof"] == 1.5 and process["wheel_gain_sd"] > 0
    with pytest.raises(ValueError, match="^runs: "):
        foresight.calibrate_spread()


def test_bad_input_raises_value_error_naming_the_argument(minimal):
    cases = [
        (lambda: minimal.predict((0.1, 0.2)), "pose: expected (x_m, y_m, theta_rad)"),
        (lambda: minimal.predict(np.zeros((3, 1))), "pose: expected"),
        (lambda: minimal.predict((0.0, math.inf, 0.0)), "pose: every value must be finite"),
        (lambda: minimal.predict("abc"), "pose:"),
        (lambda: minimal.predict(START, horizon_s=-1.0), "horizon_s:"),
        (lambda: minimal.predict(START, samples=0), "samples:"),
        (lambda: minimal.predict(START, start_sigma=(0.001,)), "start_sigma:"),
        (lambda: minimal.predict(START, start_sigma=(1.0, 0.0)), "start_sigma:"),
        (lambda: minimal.predict(START, fault="left=9"), "fault:"),
        (lambda: minimal.predict(START, fault="left=0.9@-2"), "fault:"),
        (lambda: minimal.predict(START, fault=["left=0.9", 3]), "fault:"),
        (lambda: minimal.predict(START, fault=3), "fault:"),
        (lambda: minimal.predict(START, t0_s=-1.0), "t0_s:"),
        (lambda: minimal.simulate(START, duration_s=0.0), "duration_s:"),
        (lambda: minimal.detect(t_s=np.arange(5.0), poses=np.zeros((4, 3))), "poses: expected"),
        (lambda: minimal.detect(t_s=np.zeros(5), poses=np.zeros((5, 3))), "t_s: times must"),
        (lambda: minimal.detect(t_s=np.arange(3.0), poses=np.full((3, 3), np.nan)),
         "poses: every value must be finite"),
        (lambda: minimal.detect(LONG_RUN, t_s=np.arange(3.0), poses=np.zeros((3, 3))),
         "tracking:"),
        (lambda: minimal.detect(LONG_RUN, score="loud"), "score:"),
        (lambda: minimal.detect(LONG_RUN, score="distance", false_alarm_rate_per_h=1.0),
         "false_alarm_rate_per_h:"),
        (lambda: foresight.Scene(fidelity={"preset": "raycast", "rays": 3}),
         "fidelity: unknown key 'rays'"),
        (lambda: foresight.Scene(fidelity={"rays_per_sensor": 0}), "fidelity['rays_per_sensor']"),
        (lambda: foresight.Scene(fidelity={"rays_per_sensor": 2.5}), "fidelity['rays_per_sensor']"),
        (lambda: foresight.Scene(fidelity={"dynamics": "quantum"}), "fidelity['dynamics']"),
        (lambda: foresight.Scene(fidelity={"solver_iterations": 0}),
         "fidelity['solver_iterations']"),
        (lambda: foresight.Scene(fidelity={"dt_s": 0.003}), "fidelity"),
        (lambda: foresight.Scene(fidelity=3), "fidelity:"),
        (lambda: foresight.calibrate_motion([], []), "tracking:"),
        (lambda: foresight.calibrate_ir(os.path.join(SAMPLE, "ir_sweep.csv"), model="all"),
         "model:"),
    ]
    assert_value_errors(cases)


def test_file_errors_are_the_commands_messages(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("motor:\n  steps_per_revolution: [1, 2\n")
    for kwargs, flag in [({"calibration": str(bad)}, "--calibration"),
                         ({"fidelity": str(bad)}, "--fidelity"),
                         ({"robot": str(tmp_path / "missing.urdf")}, "--robot")]:
        with pytest.raises(ValueError) as caught:
            foresight.Scene(**kwargs)
        assert str(caught.value) == cli_message("predict", "--pose", START_CLI, flag,
                                                kwargs[next(iter(kwargs))])
    with pytest.raises(ValueError) as caught:
        foresight.Scene().detect(str(bad))
    assert str(caught.value) == cli_message("detect", "--tracking", str(bad))


def test_unknown_controller_lists_the_known_ones():
    assert "braitenberg" in foresight.controller_names()
    with pytest.raises(ValueError) as caught:
        foresight.Scene(controller="pid")
    for name in foresight.controller_names():
        assert name in str(caught.value)
    assert foresight.Scene(controller="wall_follower").controller == "wall_follower"


def test_fidelity_dict_is_the_fidelity_file(tmp_path):
    settings = {"preset": "raycast", "rays_per_sensor": 3, "sensor_refresh_hz": 32.0,
                "solver_iterations": 4}
    f = tmp_path / "fidelity.yaml"
    f.write_text(yaml.safe_dump(settings))
    from_dict = foresight.Scene(fidelity=settings)
    from_file = foresight.Scene(fidelity=str(f))
    for key in ["dynamics", "sensor", "rays_per_sensor", "sensor_refresh_hz", "dt_s",
                "solver_iterations"]:
        assert from_dict.fidelity[key] == from_file.fidelity[key]
    assert from_dict.fidelity["rays_per_sensor"] == 3
    a = from_dict.predict(START, horizon_s=2.0, samples=4, seed=2)
    b = from_file.predict(START, horizon_s=2.0, samples=4, seed=2)
    assert np.array_equal(a["endpoints"], b["endpoints"])


def _fidelity_values(field):
    """Values of a fidelity field: (accepted, refused, the end of the range a refusal names)."""
    if field["type"] == "choice":
        return list(field["choices"]), [("neither", field["choices"][1])]
    if field["type"] == "flag":
        return [False, True], [(2, None)]
    lo, hi = field["lo"], field["hi"]
    cast = int if field["type"] == "integer" else float
    accepted = [cast(lo), cast(hi)] + ([cast(0)] if field["zero_means"] else [])
    below = lo - 1 if field["type"] == "integer" else lo / 2
    above = hi + 1 if field["type"] == "integer" else hi * 2
    return accepted, [(cast(below), "[%g" % lo), (cast(above), "%g]" % hi)]


def test_every_fidelity_field_is_read_alike_from_a_dict_and_a_file(tmp_path):
    fields = foresight.fidelity_fields()
    # The keys a scene reports are the table's, after its name and preset.
    assert list(foresight.Scene().fidelity) == ["name", "preset"] + [f["key"] for f in fields]
    f = tmp_path / "fidelity.yaml"
    for field in fields:
        key = field["key"]
        accepted, refused = _fidelity_values(field)
        for value in accepted:
            f.write_text(yaml.safe_dump({key: value}))
            from_dict = foresight.Scene(fidelity={key: value}).fidelity
            assert from_dict[key] == value, key
            assert foresight.Scene(fidelity=str(f)).fidelity == dict(from_dict, name=str(f))
        for value, range_end in refused:
            f.write_text(yaml.safe_dump({key: value}))
            with pytest.raises(ValueError) as in_dict:
                foresight.Scene(fidelity={key: value})
            with pytest.raises(ValueError) as in_file:
                foresight.Scene(fidelity=str(f))
            for message in [str(in_dict.value), str(in_file.value)]:
                assert "\n" not in message and (range_end is None or range_end in message), message
            assert str(in_dict.value).startswith("fidelity['%s']: " % key), in_dict.value
            assert str(f) in str(in_file.value) and key in str(in_file.value), in_file.value


def test_the_gil_is_released_while_predicting(minimal):
    """Another Python thread runs while a prediction is computed (not only between calls)."""
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    previous = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = counter[0]
        minimal.predict(START, horizon_s=20.0, samples=4000, threads=1)
        during = counter[0] - before
    finally:
        stop.set()
        worker.join()
        sys.setswitchinterval(previous)
    # Holding the GIL for the whole call, the counter could move only as the call starts and
    # ends (a handful of increments); released, it runs on the other core all along.
    assert during > 10000, during


def test_example_draws_the_three_fidelities(tmp_path):
    png = tmp_path / "clouds.png"
    example = os.path.join(REPO, "examples", "python", "endpoint_clouds.py")
    done = subprocess.run([sys.executable, example, "--samples", "30", "--out", str(png)],
                          capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    assert png.stat().st_size > 10000
    for fidelity in ["minimal", "raycast", "dynamic"]:
        assert fidelity in done.stdout


def test_paths_may_be_pathlib_paths(tmp_path):
    run = pathlib.Path(LONG_RUN)
    by_path = foresight.Scene(calibration=pathlib.Path(REPO) / "calibration" / "epuck.yaml")
    assert_windows_equal(by_path.detect(run, samples=20, seed=4),
                         foresight.Scene().detect(LONG_RUN, samples=20, seed=4))
    tracking = [pathlib.Path(r + ".tracking.csv") for r in REPEATS]
    onboard = [pathlib.Path(r + ".onboard.csv") for r in REPEATS]
    assert foresight.calibrate_motion(tracking, onboard)["wheels"] == \
        foresight.calibrate_motion([str(p) for p in tracking], [str(p) for p in onboard])["wheels"]
    sweep = pathlib.Path(SAMPLE) / "ir_sweep.csv"
    assert foresight.calibrate_ir(sweep, model="lookup")["ir_lookup"] == \
        foresight.calibrate_ir(str(sweep), model="lookup")["ir_lookup"]
    for bad in [lambda: foresight.Scene(robot=3), lambda: foresight.calibrate_ir(None),
                lambda: foresight.calibrate_motion(5, 6)]:
        with pytest.raises(ValueError):
            bad()


def test_ctrl_c_interrupts_a_long_prediction_and_detection():
    """A Ctrl-C raises KeyboardInterrupt within a short time (the rollouts poll a flag the
    module sets from Python's signal handling), not after the call (hours here)."""
    child = r'''
import sys, foresight
scene = foresight.Scene()
for name, call in [
        ("predict", lambda: scene.predict((0.2, -0.2, 0.7), horizon_s=3600.0, samples=1000000,
                                          threads=1)),
        ("detect", lambda: scene.detect(sys.argv[1], samples=1000000, threads=1))]:
    print("started " + name, flush=True)
    try:
        call()
        print("finished " + name, flush=True)
    except KeyboardInterrupt:
        print("interrupted " + name, flush=True)
'''
    p = subprocess.Popen([sys.executable, "-c", child, LONG_RUN], stdout=subprocess.PIPE,
                         text=True)
    watchdog = threading.Timer(60.0, p.kill)  # a call that ignores Ctrl-C fails, not hangs
    watchdog.start()
    try:
        for name in ["predict", "detect"]:
            assert p.stdout.readline().strip() == "started " + name
            threading.Event().wait(0.5)  # inside the call
            p.send_signal(2)  # SIGINT
            assert p.stdout.readline().strip() == "interrupted " + name
        assert p.wait(timeout=60) == 0
    finally:
        watchdog.cancel()
        p.kill()
        p.wait()


def test_a_frame_far_beyond_the_rest_is_refused_not_allocated_for(minimal):
    t = np.arange(0.0, 30.0, 0.01)
    poses = np.stack([0.1 * np.cos(t / 10), 0.1 * np.sin(t / 10), t / 10 + 1.5708], axis=1)
    t[-1] = 1e12
    with pytest.raises(ValueError, match="frame at t = 1e\\+12 s is 1e\\+11 windows after"):
        minimal.detect(t_s=t, poses=poses, samples=10)
    with pytest.raises(ValueError, match="^start_s: is 1e\\+299 windows before the first frame"):
        minimal.detect(t_s=t[:-1], poses=poses[:-1], samples=10, start_s=-1e300)


def test_integers_out_of_range_raise_value_error_and_complex_poses_are_refused(minimal):
    for kwargs, name in [({"samples": 2 ** 40}, "samples"), ({"samples": -2 ** 70}, "samples"),
                         ({"seed": -1}, "seed"), ({"seed": 2 ** 64}, "seed"),
                         ({"threads": 2 ** 31}, "threads")]:
        with pytest.raises(ValueError, match="^" + name + ": must be in"):
            minimal.predict(START, **kwargs)
    with pytest.raises(ValueError, match="^seed"):
        foresight.simulate(START, seed=-5)
    with pytest.raises(ValueError, match="^fidelity\\['substeps'\\]: must be in"):
        foresight.Scene(fidelity={"substeps": 2 ** 70})
    with pytest.raises(ValueError, match="^smooth_windows"):
        minimal.detect(LONG_RUN, smooth_windows=2 ** 63)
    with pytest.raises(TypeError, match="^samples: expected an integer"):
        minimal.predict(START, samples=2.5)
    # NumPy's integers are integers; the largest seed is a seed.
    assert_predictions_equal = lambda a, b: np.testing.assert_array_equal(a["endpoints"],
                                                                          b["endpoints"])
    assert_predictions_equal(minimal.predict(START, samples=np.int64(7), seed=np.uint64(2 ** 64 - 1)),
                             minimal.predict(START, samples=7, seed=2 ** 64 - 1))
    for pose in [np.array([0.2, -0.2, 0.7 + 1j]), [0.2, -0.2j, 0.7],
                 np.array([0.2, -0.2, 0.7], dtype=np.complex128)]:
        with pytest.raises(ValueError, match="^pose: expected real numbers, got complex ones"):
            minimal.predict(pose)
    t = np.arange(0.0, 30.0, 0.01)
    with pytest.raises(ValueError, match="^poses: expected real numbers"):
        minimal.detect(t_s=t, poses=np.zeros((len(t), 3), dtype=np.complex64))
