"""The Python module against the program: same trajectories, same errors; sample() against
state(); the problem API; the GIL released and Ctrl-C during a solve; plugins.

Run by ctest (python_module) with PYTHONPATH=build/python and OMNITRAJ_BINARY, or by hand:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import omnitraj

SOURCE = os.environ.get("OMNITRAJ_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("OMNITRAJ_BINARY", os.path.join(SOURCE, "build", "bin", "omnitraj"))
EXAMPLES = os.path.join(SOURCE, "examples")


def example(name):
    return os.path.join(EXAMPLES, name + ".json")


def without_times(doc):
    doc = dict(doc)
    doc.pop("solve_time_ms", None)
    if "feasibility" in doc:
        doc["feasibility"] = dict(doc["feasibility"])
        doc["feasibility"]["per_round"] = [
            {k: v for k, v in r.items() if k != "time_ms"} for r in doc["feasibility"]["per_round"]]
    return doc


@pytest.mark.parametrize("name,attitude_map", [("slot", "stereographic"),
                                               ("tilted_slot", "lie_algebra"),
                                               ("pitch_up", "euler_zyx")])
def test_plan_writes_what_the_cli_writes(tmp_path, name, attitude_map):
    cli_out = tmp_path / "cli.json"
    r = subprocess.run([BINARY, "plan", example(name), "-o", str(cli_out), "--attitude-map",
                        attitude_map, "-q"], capture_output=True, text=True)
    assert r.returncode in (0, 1), r.stderr
    result = omnitraj.plan(omnitraj.Problem.from_file(example(name)), attitude_map=attitude_map)
    py_out = tmp_path / "py.json"
    result.write(str(py_out))
    cli, py = json.loads(cli_out.read_text()), json.loads(py_out.read_text())
    assert without_times(cli) == without_times(py)  # every sample, bit for bit
    assert result.verified == (r.returncode == 0) == py["verified"]
    assert result.attitude_map == attitude_map
    assert json.loads(result.to_json())["samples"] == py["samples"]


def test_sample_gives_the_rotors_as_the_file_does():
    # A tilt-rotor (its map gives the angular jerk, so tilt rates too), sampled at the file's
    # own times: thrusts, tilts and tilt rates equal the file's.
    result = omnitraj.plan(omnitraj.Problem.from_file(example("slot_tilt_rotor")))
    samples = json.loads(result.to_json(sample_dt=0.05))["samples"]
    ts = np.array([row["t"] for row in samples])
    s = result.trajectory.sample(ts)
    rotors = len(samples[0]["rotor_thrust"])
    for key in ("rotor_thrust", "rotor_tilt", "rotor_tilt_rate"):
        assert s[key].shape == (len(ts), rotors), key
        np.testing.assert_array_equal(s[key], np.array([row[key] for row in samples]))
    # Without actuators there is nothing to allocate.
    plain = omnitraj.plan(omnitraj.Problem.from_file(example("slot"))).trajectory
    assert not {"rotor_thrust", "rotor_tilt", "rotor_tilt_rate"} & set(plain.sample(np.array([0.0])))


def test_sample_agrees_with_state_and_the_file():
    result = omnitraj.plan(omnitraj.Problem.from_file(example("slot")))
    traj = result.trajectory
    assert traj.pieces == len(traj.durations) == len(traj.piece_polytope)
    assert traj.coefficients.shape == (2 * traj.order * traj.pieces, 6)
    assert abs(traj.durations.sum() - traj.duration) < 1e-9
    ts = np.linspace(0.0, traj.duration, 37)
    s = traj.sample(ts)
    for key in ("position", "velocity", "acceleration", "jerk", "angular_velocity",
                "angular_acceleration", "force", "torque"):
        assert s[key].shape == (37, 3)
    assert s["attitude"].shape == (37, 4)
    for k in (0, 11, 36):
        one = traj.state(ts[k])
        for key in ("position", "velocity", "jerk", "torque"):
            np.testing.assert_array_equal(s[key][k], one[key])
        assert abs(abs(np.dot(s["attitude"][k], one["attitude"])) - 1.0) < 1e-12
    # The sign of q is continuous along the samples.
    assert np.all(np.sum(s["attitude"][1:] * s["attitude"][:-1], axis=1) > 0)
    # The samples of the file are state() at t = k dt.
    doc = json.loads(result.to_json(sample_dt=0.05))
    sample = doc["samples"][3]
    np.testing.assert_array_equal(traj.state(sample["t"])["position"], sample["position"])
    with pytest.raises(omnitraj.InputError) as e:
        traj.sample(np.array([0.0, traj.duration + 1.0]))
    assert e.value.field == "ts"
    with pytest.raises(omnitraj.InputError):
        result.write("/nonexistent-dir/t.json", sample_dt=0.0)


def test_result_reports_what_the_summary_does():
    result = omnitraj.plan(omnitraj.Problem.from_file(example("slot")))
    assert result.status == "converged" and result.verified
    assert result.iterations > 0 and result.evaluations >= result.iterations
    assert set(result.cost) >= {"total", "energy", "time", "velocity", "corridor"}
    parts = sum(v for k, v in result.cost.items() if k != "total")
    assert abs(parts - result.cost["total"]) < 1e-6 * abs(result.cost["total"]) + 1e-3
    for name, v in result.violations.items():
        assert v["ok"] and v["max_violation"] <= v["allowed"], name
    assert result.body_outside <= 0.01
    assert result.feasibility is None  # the first solve passed
    assert not result.interrupted
    # Certified between samples, as the trajectory file says.
    assert result.certified
    c = result.certificate
    assert c["certified"] and c["reason"] == "" and c["refuted_at"] is None
    assert set(c["terms"].values()) == {"certified"}
    assert -0.01 <= c["claims"]["corridor"]["min_clearance_m"] <= -result.body_outside + 1e-12


def cli_error(*args):
    r = subprocess.run([BINARY, *args], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    prefix = "omnitraj: error: "
    line = r.stderr.strip().splitlines()[0]
    assert line.startswith(prefix), r.stderr
    return line[len(prefix):]


def test_errors_carry_the_cli_text_and_their_parts(tmp_path):
    bad = tmp_path / "bad.json"
    doc = json.loads(open(example("slot")).read())
    doc["settings"]["samples_per_piece"] = 0
    bad.write_text(json.dumps(doc))
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.Problem.from_file(str(bad))
    assert str(e.value) == cli_error("plan", str(bad), "-o", str(tmp_path / "t.json"))
    assert e.value.file == str(bad)
    assert e.value.field == "settings.samples_per_piece"
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "t.json").exists()
    # Syntax errors, from text.
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.Problem.from_json('{"format": "omnitraj-problem/1",,}', name="mine")
    assert str(e.value).startswith("mine: line 1, column ")
    # A setting changed to a bad value raises and changes nothing.
    p = omnitraj.Problem.from_file(example("slot"))
    with pytest.raises(omnitraj.InputError) as e:
        p.set(feasibility_growth=-1.0)
    assert e.value.field == "settings.feasibility_growth"
    with pytest.raises(omnitraj.InputError) as e:
        p.set(no_such_setting=3)
    assert "no_such_setting" in str(e.value)
    assert p.settings["samples_per_piece"] == 16
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(p, attitude_map="quaternion_soup")
    assert e.value.field == "attitude_map"
    # What the reader cannot judge alone, the Planner does, as in the CLI.
    p.set(feasibility_growth=1.0)
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(p)
    assert e.value.field == "settings.feasibility_growth"
    p.set(feasibility_growth=10.0)
    # A term type nobody registered.
    p.add_term("no_such_term", 1.0)
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(p)
    assert "no_such_term" in str(e.value)


def skip_without_solver(name):
    """A test of a solver from an optional library skips in a build that leaves it out."""
    if name not in {e["name"] for e in omnitraj.solvers()}:
        pytest.skip(f"the solver {name} is not built in")


def test_problem_api_terms_settings_arrays(tmp_path):
    skip_without_solver("nlopt_lbfgs")
    p = omnitraj.Problem.from_file(example("slot"))
    assert p.term_names() == ["velocity", "acceleration", "angular_velocity", "corridor"]
    assert p.add_term("velocity", 50.0, max=0.5) == "velocity_2"
    assert p.add_term("jerk", 1.0, name="smooth", max=8.0) == "smooth"
    terms = {t["name"]: t for t in p.terms()}
    assert terms["velocity_2"]["params"] == {"max": 0.5} and terms["smooth"]["type"] == "jerk"
    p.set_weight("smooth", 2.0)
    p.set_enabled("velocity_2", False)
    p.remove_term("smooth")
    with pytest.raises(IndexError):
        p.set_weight("smooth", 1.0)
    p.set(samples_per_piece=8, solver="nlopt_lbfgs")
    assert p.settings["samples_per_piece"] == 8 and p.settings["solver"] == "nlopt_lbfgs"
    # Arrays in and out, and a round trip through the file format.
    assert p.shape.shape == (8, 3)
    p.shape = p.shape * 0.9
    A, b = p.corridor[0]
    assert A.shape[1] == 3 and A.shape[0] == b.shape[0]
    p.start.position = np.array([p.start.position[0], 0.0, p.start.position[2]])
    start = p.start
    start.velocity = np.zeros(3)
    p.start = start
    with pytest.raises(omnitraj.InputError) as e:
        p.corridor = [(A, b[:-1])]
    assert e.value.field == "corridor[0]"
    back = omnitraj.problem_from_dict(omnitraj.problem_to_dict(p))
    assert back.term_names() == p.term_names()
    assert back.settings == p.settings
    np.testing.assert_array_equal(back.shape, p.shape)
    path = tmp_path / "p.json"
    p.write(str(path))
    assert omnitraj.Problem.from_file(str(path)).terms() == p.terms()
    result = omnitraj.plan(back)
    assert result.solver == "nlopt_lbfgs"
    assert result.verified, result.message


def slow_problem():
    # Many samples per piece and a tight tolerance: a solve of a second or more.
    p = omnitraj.Problem.from_file(example("open_space"))
    p.set(samples_per_piece=512, function_tolerance=1e-12, gradient_tolerance=1e-12,
          max_iterations=100000, time_limit=60, feasibility_rounds=0)
    return p


def test_the_gil_is_released_while_solving():
    stamps = []
    stop = threading.Event()

    def spin():  # notes the time every 10 ms for as long as it runs
        last = 0.0
        while not stop.is_set():
            now = time.monotonic()
            if now - last > 0.01:
                stamps.append(now)
                last = now

    problem = slow_problem()
    problem.set(time_limit=1.0)
    # A long switch interval: the other thread runs inside the solve only if the GIL is
    # released there; otherwise only before the call and after it returns.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.5)
    worker = threading.Thread(target=spin)
    worker.start()
    try:
        started = time.monotonic()
        result = omnitraj.plan(problem)
    finally:
        stop.set()
        worker.join()
        sys.setswitchinterval(interval)
    solve = result.solve_time_ms / 1e3
    assert result.iterations > 0 and solve > 0.5, solve
    inside = [t for t in stamps if started + 0.1 < t < started + 0.9 * solve]
    assert len(inside) > 10, (len(stamps), solve)


def test_ctrl_c_stops_the_solve_with_the_best_trajectory_so_far():
    def interrupt():
        time.sleep(0.3)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    started = time.monotonic()
    result = omnitraj.plan(slow_problem())
    elapsed = time.monotonic() - started
    assert result.interrupted, (result.status, elapsed)
    assert result.status == "stopped"
    assert result.trajectory.duration > 0.0
    assert elapsed < 30.0


def test_registries_and_plugins():
    names = {e["name"] for e in omnitraj.penalties()}
    assert {"velocity", "corridor", "jerk"} <= names
    assert {e["name"] for e in omnitraj.attitude_maps()} == {"stereographic", "euler_zyx",
                                                             "lie_algebra"}
    assert "lbfgs" in {e["name"] for e in omnitraj.solvers()}
    assert all(e["description"] for e in omnitraj.solvers())
    plugin = os.path.join(os.path.dirname(BINARY), "..", "plugins", "libclearance.so")
    if not os.path.exists(plugin):
        pytest.skip("the example plugins are not built")
    loaded = omnitraj.load_plugin(plugin)
    assert loaded["penalties"] and loaded["penalties"][0] in {e["name"] for e in omnitraj.penalties()}
    with pytest.raises(omnitraj.InputError):
        omnitraj.load_plugin("/nonexistent/libnothing.so")


def test_the_example_in_docs_python_md_runs(tmp_path, monkeypatch, capsys):
    text = open(os.path.join(SOURCE, "docs", "python.md")).read()
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    assert len(code.strip().splitlines()) <= 20
    monkeypatch.chdir(tmp_path)
    exec(compile(code.replace('"examples/', '"' + EXAMPLES + '/'), "docs/python.md", "exec"), {})
    out = capsys.readouterr().out
    assert out.count(" converged True ") == 3, out
    assert (tmp_path / "slot.traj.json").exists()
