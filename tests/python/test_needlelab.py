"""The needlelab Python module against the command line (run by ctest: python.pytest).

NEEDLELAB_EXE is the build's needlelab program, NEEDLELAB_SOURCE_DIR the source tree; the
module comes from PYTHONPATH (the build's python/ directory)."""

import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import needlelab

EXE = os.environ["NEEDLELAB_EXE"]
SOURCE = pathlib.Path(os.environ["NEEDLELAB_SOURCE_DIR"])
PHANTOM = str(SOURCE / "phantoms" / "prostate.json")


def cli(*args, check=True):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stderr
    return r


def cli_message(stderr):
    """The CLI's error line without its program prefix."""
    first = stderr.strip().splitlines()[0]
    assert first.startswith("needlelab: ")
    return first[len("needlelab: "):]


@pytest.fixture(scope="module")
def model():
    return needlelab.Model(needlelab.load_phantom(PHANTOM))


def assert_close(a, b, tol=1e-12):
    assert abs(a - b) <= tol * max(1.0, abs(b)), (a, b)


def assert_like_cli_json(result, j):
    assert result.converged == j["converged"]
    for k in ("x_mm", "y_mm", "slope"):
        assert_close(result.tip[k], j["tip"][k])
    for k, v in j["inputs"].items():
        assert_close(result.inputs[k], v)
    for k, v in j["reactions"].items():
        assert_close(result.reactions[k], v)
    assert_close(result.min_stretch, j["min_stretch"])
    assert_close(result.min_stretch_x_mm, j["min_stretch_x_mm"])
    assert result.over_compressed == j["over_compressed"]
    assert result.contact_points == j["contact_points"]
    assert result.solves == j["solves"]
    assert result.newton_iterations == j["newton_iterations"]


def read_shape_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) if r[k] else math.nan for r in rows]) for k in rows[0]}


@pytest.mark.parametrize("depth,y_entry", [(30.0, 0.0), (69.0, 1.5), (95.0, -2.0)])
def test_insert_equals_the_cli(model, depth, y_entry):
    j = json.loads(cli("insert", "--phantom", PHANTOM, "--depth", depth, "--y-entry", y_entry, "--json").stdout)
    r = model.insert(depth, y_entry_mm=y_entry)
    assert r.converged
    assert_close(r.tip["x_mm"], depth)
    assert_like_cli_json(r, j)


def test_bevel_rotation_equals_the_cli(model):
    # The bevel turns at 20 and 45 mm: the CLI's --bevel-flips, and the same answer.
    j = json.loads(cli("insert", "--phantom", PHANTOM, "--depth", "60", "--bevel-flips", "20,45",
                       "--json").stdout)
    r = model.insert(60.0, bevel_flips=[20.0, 45.0])
    assert_like_cli_json(r, j)
    assert r.bevel["flips"] == j["bevel"]["flips"] == 2
    assert r.bevel["orientation"] == j["bevel"]["orientation"] == 1
    assert r.bevel["p_bevel"] == j["bevel"]["p_bevel"] == pytest.approx(2 * 0.1)  # flips × flip_cost
    straight = model.insert(60.0)
    assert straight.bevel["flips"] == 0
    assert r.tip["y_mm"] > straight.tip["y_mm"] + 0.5  # turned for 25 mm: bent less toward -y
    d = model.insert(60.0, bevel_duty=0.5)
    assert d.bevel["flips"] > 100  # alternating: a flip per contact point
    with pytest.raises(ValueError, match=r"bevel_duty: 1.5 must lie in \[0, 1\]"):
        model.insert(30.0, bevel_duty=1.5)
    with pytest.raises(ValueError, match=r"bevel_flips: flip depths must ascend"):
        model.insert(30.0, bevel_flips=[10.0, 5.0])


def test_lateral_inputs_have_the_models_range(model):
    # As the CLI: within 100 mm of the axis, base and template within 0.2 × 170 mm of the entry.
    with pytest.raises(ValueError, match=r"y_entry_mm: 1e\+12 mm is outside \[-100, 100\] mm"):
        model.insert(30.0, y_entry_mm=1e12)
    with pytest.raises(ValueError, match=r"base_y_mm: 1000000 mm is outside"):
        model.solve(50.0, base_y_mm=1e6, template_y_mm=0.0)
    with pytest.raises(ValueError, match=r"template_y_mm: 40 mm from the entry offset is more than 34 mm"):
        model.solve(50.0, base_y_mm=0.0, template_y_mm=40.0)
    assert model.insert(30.0, y_entry_mm=100.0).converged


def test_solve_equals_the_cli_and_its_shape_csv(model, tmp_path):
    shape_csv = tmp_path / "shape.csv"
    j = json.loads(cli("solve", "--phantom", PHANTOM, "--depth", 69, "--base-y", 2, "--template-y", -1,
                       "--json", "--shape-csv", shape_csv).stdout)
    r = model.solve(69.0, base_y_mm=2.0, template_y_mm=-1.0)
    assert_like_cli_json(r, j)
    expected = read_shape_csv(shape_csv)
    assert set(r.shape) == set(expected)
    for k, column in expected.items():
        got = r.shape[k]
        assert isinstance(got, np.ndarray) and got.dtype == np.float64 and got.shape == column.shape
        # The CSV prints 10 significant digits; no tissue has been cut before the skin (NaN).
        assert np.array_equal(np.isnan(got), np.isnan(column)), k
        ok = ~np.isnan(column)
        np.testing.assert_allclose(got[ok], column[ok], rtol=1e-9, atol=1e-12, err_msg=k)
    assert np.isnan(r.shape["rest_y_mm"][0]) and not np.isnan(r.shape["rest_y_mm"][-1])
    # The needle's base follows the input, its tip is the reported tip.
    assert_close(r.shape["y_mm"][0], 2.0)
    assert_close(r.shape["y_mm"][-1], r.tip["y_mm"])


def test_a_supported_layer_reports_its_displacement_and_force_as_the_cli():
    # elastic-gland: the prostate on a lateral spring K; K·u = force_n, the same as the CLI.
    scenario = str(SOURCE / "phantoms" / "scenarios" / "elastic-gland.json")
    k = json.load(open(scenario))["motion"][0]["support_n_per_mm"]
    j = json.loads(cli("solve", "--phantom", scenario, "--depth", 60, "--base-y", 1.5, "--template-y", -1,
                       "--json").stdout)
    r = needlelab.Model(needlelab.load_phantom(scenario)).solve(60.0, base_y_mm=1.5, template_y_mm=-1.0)
    assert [m["layer"] for m in r.motion] == ["prostate"]
    m = r.motion[0]
    assert abs(m["lateral_mm"]) > 0.1
    assert_close(k * m["lateral_mm"], m["force_n"], 1e-8)
    assert_close(m["lateral_mm"], j["motion"][0]["lateral_mm"], 1e-12)
    assert_close(m["force_n"], j["motion"][0]["force_n"], 1e-12)
    drift = needlelab.Model(needlelab.load_phantom(str(SOURCE / "phantoms" / "scenarios" / "drift-lateral.json")))
    assert drift.insert(50.0).motion[0]["force_n"] is None


def test_a_study_from_python_writes_what_the_cli_writes(tmp_path):
    options = ["--targets", "1,9", "--controllers", "data,mech-50", "--jobs", "2"]
    cli("study", "--phantom", PHANTOM, "--out", tmp_path / "cli", "--quiet", *options)
    s = needlelab.study(PHANTOM, out=tmp_path / "py", targets=[1, 9], controllers=["data", "mech-50"], jobs=2)
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert (py_dir / "summary.csv").read_bytes() == (cli_dir / "summary.csv").read_bytes()
    runs = sorted(p.name for p in (cli_dir / "runs").iterdir())
    assert runs == sorted(p.name for p in (py_dir / "runs").iterdir())
    assert len([r for r in runs if r.endswith(".csv")]) == 8
    for name in runs:
        assert (py_dir / "runs" / name).read_bytes() == (cli_dir / "runs" / name).read_bytes(), name
    with open(cli_dir / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(s.summary) == len(rows) == 8 and s.samples == []
    for got, row in zip(s.summary, rows):
        assert got["target"] == int(row["target"]) and got["controller"] == row["controller"]
        assert got["final_err_mm"] == float(row["final_err_mm"])
        assert isinstance(got["deflection_mm"], float)  # a float column, even where a value is whole
    assert "8 runs" in s.report or "of 8 runs" in s.report


def test_a_monte_carlo_study_returns_its_samples_as_the_cli_writes_them(tmp_path):
    options = dict(targets=[9], tasks=["point"], controllers=["data"], samples=3, seed=7,
                   vary="mu:0.3", sensor="gaussian:0.5", runs="none")
    s = needlelab.study(PHANTOM, out=tmp_path / "py", **options)
    cli("study", "--phantom", PHANTOM, "--out", tmp_path / "cli", "--quiet", "--targets", 9, "--tasks", "point",
        "--controllers", "data", "--samples", 3, "--seed", 7, "--vary", "mu:0.3", "--sensor", "gaussian:0.5",
        "--runs", "none")
    for f in ("samples.csv", "summary.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert len(s.samples) == 3
    assert [r["sample"] for r in s.samples] == [0, 1, 2]
    assert len({r["pass_distance_mm"] for r in s.samples}) == 3  # the samples differ


def test_a_control_run_steps_as_the_study_runs_it(model, tmp_path):
    s = needlelab.study(PHANTOM, targets=[9], tasks=["point"], controllers=["mech+50"])
    row = s.summary[0]
    run = needlelab.ControlRun(model, 9, task="point", controller="mech+50")
    first = run.step()
    assert first["step"] == 0 and first["inputs"].shape == (3,) and first["jacobian"].shape == (3, 3)
    assert run.run_to_end() == row["stop_reason"] == "goal"
    history = run.history
    assert len(history) == row["steps"] and history[0]["err_mm"] == first["err_mm"]
    # The summary prints 8 significant digits.
    assert history[-1]["err_mm"] == pytest.approx(row["final_err_mm"], rel=1e-7)
    assert run.effort["p_base"] == pytest.approx(row["p_base"], rel=1e-6)
    assert run.effort["p_template"] == pytest.approx(row["p_template"], rel=1e-6)
    assert run.plan["y_entry_mm"] == pytest.approx(row["y_entry_mm"], rel=1e-7)
    # reset() starts over: the same steps again.
    run.reset()
    assert run.history == [] and not run.finished
    again = run.step()
    np.testing.assert_array_equal(again["inputs"], first["inputs"])
    assert again["err_mm"] == first["err_mm"]


def test_a_layer_dict_has_every_field_of_the_table_and_the_file():
    p = needlelab.load_phantom(PHANTOM)
    with open(PHANTOM, encoding="utf-8") as f:
        written = json.load(f)["layers"]
    keys = [f["key"] for f in needlelab.layer_fields()]
    assert all(f["label"] and f["help"] for f in needlelab.layer_fields())
    assert len(p.layers) == len(written)
    for layer, in_file in zip(p.layers, written):
        assert list(layer.keys()) == keys
        # What the file has, the dict has (a field written only when set may be absent).
        assert {k: layer[k] for k in in_file} == in_file


def test_a_step_dict_has_every_field_of_the_table(model):
    run = needlelab.ControlRun(model, 9, task="point", controller="mech+50")
    step = run.step()
    fields = needlelab.step_fields()
    # Then the structured fields (their size varies: no row of their own), empty here.
    assert [f["key"] for f in fields] + ["motion", "predicted"] == list(step.keys())
    assert step["motion"] == [] and step["predicted"] == []
    assert all(f["label"] and f["help"] for f in fields)
    # Each value has its field's type: the table's vectors and matrices as arrays.
    assert step["filter_gain"].shape == (3, 3) and step["y_est"].shape == (3,)
    assert isinstance(step["step"], int) and isinstance(step["damped"], bool)
    assert step["stop"] == "running" and step["message"] == ""


def test_a_phantom_round_trips_and_its_targets_are_validated(tmp_path):
    p = needlelab.load_phantom(PHANTOM)
    targets = p.targets
    assert len(targets) == 12 and {"id", "name", "depth_mm", "y_mm", "slope"} <= set(targets[0])
    p.targets = targets + [{"id": 42, "name": "extra", "depth_mm": 60.0, "y_mm": 1.0}]
    path = tmp_path / "edited.json"
    needlelab.save_phantom(p, str(path))
    back = needlelab.load_phantom(str(path))
    assert back == p and back.targets[-1]["name"] == "extra" and back.targets[-1]["slope"] is None
    with pytest.raises(ValueError, match="42"):
        p.targets = p.targets + [{"id": 42, "depth_mm": 50.0, "y_mm": 0.0}]  # a second id 42
    with pytest.raises(ValueError):
        p.targets = [{"id": 1, "depth_mm": 5000.0, "y_mm": 0.0}]  # beyond the tissue
    assert len(p.targets) == 13  # refused assignments change nothing


def test_a_reused_out_directory_returns_only_this_studys_rows(tmp_path):
    needlelab.study(PHANTOM, out=tmp_path, targets=[9], tasks=["point"], controllers=["data"], samples=2, runs="none")
    s = needlelab.study(PHANTOM, out=tmp_path, targets=[1], tasks=["path"], controllers=["data"])
    assert s.samples == [] and [r["target"] for r in s.summary] == [1]


def test_the_module_uses_the_source_trees_phantoms_in_a_build_tree():
    assert needlelab.default_phantom() == PHANTOM


def test_a_control_run_is_safe_to_use_from_two_threads(model):
    run = needlelab.ControlRun(model, 9, task="point", controller="data")
    stop = threading.Event()
    seen = []
    def reader():
        while not stop.is_set():
            seen.append(len(run.history))
            run.effort
    t = threading.Thread(target=reader)
    t.start()
    try:
        assert run.run_to_end() == "goal"
        for _ in range(3):
            run.reset()
            run.step()
    finally:
        stop.set()
        t.join()
    assert len(run.history) == 1 and seen


def test_a_study_of_an_edited_phantom_object():
    p = needlelab.load_phantom(PHANTOM)
    p.targets = [{"id": 5, "name": "edited", "depth_mm": 50.0, "y_mm": -2.0}]
    s = needlelab.study(p, controllers=["data"], tasks=["point"])
    assert [(r["target"], r["depth_mm"], r["controller"]) for r in s.summary] == [(5, 50.0, "data")]
    assert s.out is None  # no directory was asked for: the files went with the scratch one


def test_bad_input_raises_with_the_cli_message(model, tmp_path):
    bad = tmp_path / "bad.json"
    text = (SOURCE / "phantoms" / "prostate.json").read_text()
    doc = json.loads(text)
    doc["layers"][2]["x_end_mm"] = doc["layers"][2]["x_start_mm"] - 1.0
    bad.write_text(json.dumps(doc))
    expected = cli_message(cli("insert", "--phantom", bad, "--depth", 30, check=False).stderr)
    with pytest.raises(needlelab.NeedleLabError) as e:
        needlelab.load_phantom(str(bad))
    assert str(e.value) == expected and "bad.json" in expected and "layers[2].x_end_mm" in expected

    r = cli("study", "--phantom", PHANTOM, "--out", tmp_path / "x", "--targets", "99", check=False)
    assert r.returncode == 2
    with pytest.raises(needlelab.NeedleLabError) as e:
        needlelab.study(PHANTOM, targets=[99])
    assert str(e.value) == cli_message(r.stderr)

    with pytest.raises(needlelab.NeedleLabError, match="--sensor"):
        needlelab.study(PHANTOM, targets=[1], samples=2, sensor="laser")
    with pytest.raises(needlelab.NeedleLabError, match="--colour"):
        needlelab.study(PHANTOM, colour="red")
    with pytest.raises(ValueError, match="needle length"):
        model.insert(5000.0)
    with pytest.raises(ValueError, match="finite"):
        model.solve(60.0, math.nan, 0.0)
    with pytest.raises(needlelab.NeedleLabError, match="mech"):
        needlelab.ControlRun(model, 1, controller="magic")
    with pytest.raises(ValueError, match="task"):
        needlelab.ControlRun(model, 1, task="circle")
    with pytest.raises(ValueError, match="not in phantom"):
        needlelab.ControlRun(model, 99)
    with pytest.raises(TypeError, match="needlelab.Model"):
        needlelab.ControlRun(needlelab.load_phantom(PHANTOM), 1)
    assert issubclass(needlelab.NeedleLabError, ValueError)
    # The model's phantom is a copy: editing it leaves the model as it was.
    edited = model.phantom
    edited.targets = []
    assert len(model.phantom.targets) == 12


def test_a_study_releases_the_gil():
    # While a study runs in a thread, this thread keeps running Python. With the GIL held for
    # the whole study, this loop would stall once for the study's whole duration.
    duration = []
    def work():
        t0 = time.monotonic()
        needlelab.study(PHANTOM, jobs=1)
        duration.append(time.monotonic() - t0)
    t = threading.Thread(target=work)
    last, longest_stall = time.monotonic(), 0.0  # before start(): a stall inside it counts too
    t.start()
    while t.is_alive():
        now = time.monotonic()
        longest_stall = max(longest_stall, now - last)
        last = now
    t.join()
    assert duration and duration[0] > 0.2
    assert longest_stall < 0.1 * duration[0], (longest_stall, duration[0])  # 2 ms here; 0.9 s held


def test_version_and_command_line():
    status, out, _ = needlelab.run_cli("--version")
    assert status == 0 and out.strip() == f"needlelab {needlelab.__version__}"
    assert cli("--version").stdout.strip() == out.strip()
    assert pathlib.Path(needlelab.default_phantom()).is_file()


def test_the_table2_example_runs_and_plots(tmp_path):
    png = tmp_path / "table2.png"
    r = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / "table2.py"), "--out", str(png)],
                       capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stderr
    assert "96 of 96 runs reached the goal" in r.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000


@pytest.mark.parametrize("target", [1.0, 2**70, -2**70, True, "1", None])
def test_a_target_id_that_is_not_an_int_raises_needlelab_error(model, target):
    # pybind11's own cast raised RuntimeError for 1.0 and 2**70.
    with pytest.raises(needlelab.NeedleLabError, match="target"):
        needlelab.ControlRun(model, target)
    p = needlelab.load_phantom(PHANTOM)
    with pytest.raises(needlelab.NeedleLabError, match="target id"):
        p.targets = [{"id": target, "depth_mm": 50.0, "y_mm": -2.0}]
    with pytest.raises(needlelab.NeedleLabError, match="target"):
        needlelab.ControlRun(model, {"id": target, "depth_mm": 50.0, "y_mm": -2.0})


def test_a_target_field_of_the_wrong_type_raises_needlelab_error():
    p = needlelab.load_phantom(PHANTOM)
    with pytest.raises(needlelab.NeedleLabError, match="depth_mm"):
        p.targets = [{"id": 1, "depth_mm": "deep", "y_mm": -2.0}]
    with pytest.raises(needlelab.NeedleLabError, match="name"):
        p.targets = [{"id": 1, "name": 7, "depth_mm": 50.0, "y_mm": -2.0}]
    with pytest.raises(needlelab.NeedleLabError, match="not a dict"):
        p.targets = [1]


def test_an_empty_phantom_path_is_an_error_not_the_bundled_phantom():
    with pytest.raises(needlelab.NeedleLabError, match="--phantom: an empty path"):
        needlelab.study(phantom="", targets=[1])
