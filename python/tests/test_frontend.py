"""Maps and corridors from Python against `omnitraj map` and `omnitraj corridor`; a point
cloud as an array; a planned flight that keeps clear of the map's obstacles; bench rows as a
DataFrame."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import omnitraj

SOURCE = os.environ.get("OMNITRAJ_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("OMNITRAJ_BINARY", os.path.join(SOURCE, "build", "bin", "omnitraj"))


def test_map_and_corridor_are_the_programs(tmp_path):
    size = np.array([14.0, 14.0, 4.0])
    subprocess.run([BINARY, "map", "-o", str(tmp_path / "m.json"), "--seed", "3", "--size",
                    "14,14,4", "--cylinders", "25", "--rings", "3", "-q"], check=True)
    subprocess.run([BINARY, "corridor", str(tmp_path / "m.json"), "-o", str(tmp_path / "p.json"),
                    "-q"], check=True)
    made = omnitraj.random_map(seed=3, size=size, cylinders=25, rings=3)
    assert json.loads(made.to_json()) == json.load(open(tmp_path / "m.json"))
    problem, info = omnitraj.corridor(omnitraj.Map.from_file(str(tmp_path / "m.json")))
    assert json.loads(problem.to_json()) == json.load(open(tmp_path / "p.json"))
    assert info["polytopes"] == len(problem.corridor) and info["expanded"] > 0
    assert info["path"].shape[1] == 3
    result = omnitraj.plan(problem)
    assert result.verified, result.message
    s = result.trajectory.sample(np.linspace(0.0, result.trajectory.duration, 500))
    # The centre keeps more than the body's half-width (0.5 m) from every obstacle.
    assert made.distance(s["position"]).min() > 0.5


def test_corridor_through_an_opening_that_needs_a_turn(tmp_path):
    # A door narrower than the body's width: the grid finds no path, auto the body's in SE(3),
    # the same corridor as `omnitraj corridor --front-end auto` writes.
    subprocess.run([BINARY, "world", "rooms", "-o", str(tmp_path / "w.json"), "--pairs",
                    str(tmp_path / "pairs.json"), "-q"], check=True)
    pair = next(p for p in json.load(open(tmp_path / "pairs.json"))["pairs"]
                if p["label"] == "needs_turn")
    world = omnitraj.Map.from_file(str(tmp_path / "w.json"))
    start, goal = np.array(pair["start"]), np.array(pair["goal"])
    with pytest.raises(omnitraj.PathNotFound):
        omnitraj.corridor(world, start=start, goal=goal)
    problem, info = omnitraj.corridor(world, start=start, goal=goal, front_end="auto")
    assert info["front_end"] == "se3" and info["turns"] >= 1
    assert info["attitudes"].shape == (info["path"].shape[0], 4)
    xyz = lambda v: ",".join(repr(float(x)) for x in v)
    subprocess.run([BINARY, "corridor", str(tmp_path / "w.json"), "-o", str(tmp_path / "p.json"),
                    "--start=" + xyz(start), "--goal=" + xyz(goal), "--front-end", "auto", "-q"],
                   check=True)
    assert json.loads(problem.to_json()) == json.load(open(tmp_path / "p.json"))
    result = omnitraj.plan(problem)
    assert result.verified, result.message
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.corridor(world, start=start, goal=goal, front_end="rrt")
    assert e.value.field == "front_end"


def test_point_cloud_and_errors():
    # A wall of points at x = 5 with a gap: the path goes through the gap.
    ys, zs = np.meshgrid(np.arange(0.0, 10.01, 0.1), np.arange(0.0, 4.01, 0.1))
    wall = np.column_stack([np.full(ys.size, 5.0), ys.ravel(), zs.ravel()])
    gap = (np.abs(wall[:, 1] - 5.0) < 1.2) & (np.abs(wall[:, 2] - 2.0) < 1.2)
    lo, hi = np.array([0.0, 0.0, 0.0]), np.array([10.0, 10.0, 4.0])
    cloud = omnitraj.Map.from_points(wall[~gap], voxel=0.2, lo=lo, hi=hi)
    assert cloud.obstacle_count > 0
    start, goal = np.array([2.0, 5.0, 2.0]), np.array([8.0, 5.0, 2.0])
    problem, info = omnitraj.corridor(cloud, start=start, goal=goal)
    assert len(problem.corridor) >= 1
    assert np.all(np.abs(info["path"][:, 1] - 5.0) < 1.2)  # through the gap
    result = omnitraj.plan(problem)
    assert result.verified, result.message
    with pytest.raises(omnitraj.PathNotFound):  # the wall closes the whole box
        omnitraj.corridor(omnitraj.Map.from_points(wall, voxel=0.2, lo=lo, hi=hi),
                          start=start, goal=goal)
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.corridor(cloud)
    assert e.value.field == "start"
    with pytest.raises(omnitraj.InputError):
        omnitraj.random_map(size=np.array([2.0, 2.0, 2.0]))
    with pytest.raises(omnitraj.InputError):
        omnitraj.Map.from_file("/nonexistent/map.json")


def test_bench_rows_as_a_dataframe(tmp_path):
    pandas = pytest.importorskip("pandas")
    rows = tmp_path / "rows.jsonl"
    subprocess.run([BINARY, "bench", os.path.join(SOURCE, "examples", "slot.json"),
                    "--attitude-maps", "stereographic,euler_zyx", "-q", "--jsonl", str(rows)],
                   check=True, capture_output=True)
    df = omnitraj.read_rows(str(rows))
    assert isinstance(df, pandas.DataFrame)
    assert len(df) == 2 and set(df["attitude_map"]) == {"stereographic", "euler_zyx"}
    assert "max_violation.velocity" in df.columns
    assert df["verified"].all()


def test_the_ablation_example_runs(tmp_path):
    script = os.path.join(SOURCE, "examples", "python", "ablation.py")
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path), "--suite", "2",
                        "--binary", BINARY], capture_output=True, text=True, env=os.environ)
    assert r.returncode == 0, r.stderr
    examples = [f for f in os.listdir(os.path.join(SOURCE, "examples")) if f.endswith(".json")]
    assert f"{len(examples) + 2} problems x 3 attitude maps" in r.stdout, r.stdout
    for m in ("stereographic", "euler_zyx", "lie_algebra"):
        assert m in r.stdout
    rows = [json.loads(line) for line in open(tmp_path / "rows.jsonl")]
    assert len(rows) == 3 * (len(examples) + 2) and all("solve_time_ms" in row for row in rows)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    png = tmp_path / "ablation.png"
    assert png.exists() and png.read_bytes()[1:4] == b"PNG"


def test_world_files_and_the_users_body(tmp_path):
    """A mesh world as the program writes it, read as `omnitraj map --from` reads it, planned
    for a vehicle whose shape is a mesh."""
    mesh = tmp_path / "rooms.obj"
    pairs = tmp_path / "pairs.json"
    subprocess.run([BINARY, "world", "rooms", "-o", str(mesh), "--pairs", str(pairs), "-q"],
                   check=True)
    subprocess.run([BINARY, "map", "--from", str(mesh), "-o", str(tmp_path / "m.json"), "-q"],
                   check=True)
    world = omnitraj.Map.from_world(str(mesh))
    assert world.triangles > 100
    assert json.loads(world.to_json()) == json.load(open(tmp_path / "m.json"))
    body = tmp_path / "body.obj"
    corners = [(x, y, z) for x in (-0.4, 0.4) for y in (-0.3, 0.3) for z in (-0.1, 0.1)]
    body.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners) +
                    "f 1 2 4\nf 1 4 3\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
                    "f 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\nf 2 4 8\nf 2 8 6\n")
    vehicle = tmp_path / "vehicle.json"
    vehicle.write_text(json.dumps({"mass": 1.2, "inertia": [0.02, 0.02, 0.03],
                                   "shape": "body.obj"}))
    pair = next(p for p in json.load(open(pairs))["pairs"] if p["label"] == "passable")
    problem, info = omnitraj.corridor(world, start=np.array(pair["start"]),
                                      goal=np.array(pair["goal"]), vehicle=str(vehicle))
    assert json.loads(problem.to_json())["vehicle"]["mass"] == 1.2
    result = omnitraj.plan(problem)
    assert result.verified, result.message
    with pytest.raises(omnitraj.InputError):
        omnitraj.Map.from_world(str(tmp_path / "missing.dae"))
