"""Controllers written in Python: ControlRun(controller=obj), study(controller=obj),
Model.tip_jacobian (run by ctest: python.pytest, with test_needlelab.py's environment)."""

import gc
import importlib.util
import math
import os
import pathlib
import subprocess
import sys
import threading
import weakref

import numpy as np
import pytest

import needlelab

SOURCE = pathlib.Path(os.environ["NEEDLELAB_SOURCE_DIR"])
PHANTOM = str(SOURCE / "phantoms" / "prostate.json")
GRID_WORST = str(SOURCE / "phantoms" / "scenarios" / "grid-worst.json")
EXAMPLE = SOURCE / "examples" / "python" / "my_controller.py"


@pytest.fixture(scope="module")
def model():
    return needlelab.Model(needlelab.load_phantom(PHANTOM))


class PythonMech:
    """The built-in `mech` controller (MODEL.md §7, core/control/law.cpp) in Python: J by
    central differences of the model at the plant's state, Δx = −J⁺·Kp·(y − y_d) through the
    SVD, damped least squares past the condition bound, then regulation (when the settings
    regulate), the insertion step bound and the lateral workspace."""

    def __init__(self, model):
        self.model = model
        self.run = None
        self.jacobians_equal = True

    def reset(self, run):
        self.run = run

    def step(self, r):
        j = self.model.tip_jacobian(self.run.state)
        self.jacobians_equal = self.jacobians_equal and np.array_equal(j, r["jacobian"])
        lim = r["limits"]
        u_, s, vt = np.linalg.svd(j)
        lam = s[0] / lim["condition_bound"] if s[0] / s[-1] > lim["condition_bound"] else 0.0
        dx = -(vt.T @ ((s / (s**2 + lam**2)) * (u_.T @ (r["kp"] * r["error"]))))
        if lim["regulate"]:
            m = max(abs(dx[1]), abs(dx[2]))
            if m > lim["regulation_bound_mm"]:
                dx[1:] *= lim["regulation_bound_mm"] / m
        dx[0] = np.clip(dx[0], -lim["max_insertion_step_mm"], lim["max_insertion_step_mm"])
        u = r["inputs"]
        dx[1:] = np.clip(u[1:] + dx[1:], -lim["lateral_limit_mm"], lim["lateral_limit_mm"]) - u[1:]
        return {"insert": dx[0], "base": dx[1], "template": dx[2]}


class Fixed:
    """Returns the same answer every step (raising it if it is an exception)."""

    def __init__(self, answer):
        self.answer = answer

    def step(self, record):
        if isinstance(self.answer, BaseException):
            raise self.answer
        return self.answer


def load_example():
    spec = importlib.util.spec_from_file_location("my_controller", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_python_mech_gets_the_built_in_runs_steps_and_final_error(model):
    ids = [t["id"] for t in model.phantom.targets]
    assert len(ids) == 12
    for target in ids:
        for task in ("path", "point"):
            builtin = needlelab.ControlRun(model, target, task, "mech")
            builtin.run_to_end()
            law = PythonMech(model)
            run = needlelab.ControlRun(model, target, task, law)
            run.run_to_end()
            where = f"target {target} {task}"
            assert run.stop_reason == builtin.stop_reason == "goal", where
            assert len(run.history) == len(builtin.history), where
            assert abs(run.history[-1]["err_mm"] - builtin.history[-1]["err_mm"]) <= 1e-9, where
            # Model.tip_jacobian at run.state is the mech controller's J, to the bit.
            assert law.jacobians_equal, where
            assert run.controller == "PythonMech" and run.python_controller is law


def test_tip_jacobian_exact_is_mech_exacts_and_near_central_differences(model):
    run = needlelab.ControlRun(model, 9, "point", "mech-exact")
    for _ in range(30):
        state = run.state
        record = run.step()
        exact = model.tip_jacobian(state, method="exact")
        np.testing.assert_array_equal(exact, record["jacobian"])
        np.testing.assert_allclose(model.tip_jacobian(state), exact, rtol=0, atol=1e-5)
    solved = model.solve(69.0, 1.0, -1.0)
    assert solved.state.inputs == solved.inputs
    j = model.tip_jacobian(solved.state, "exact")
    assert j.shape == (3, 3) and j[0, 0] == pytest.approx(1.0, abs=1e-6)
    with pytest.raises(needlelab.NeedleLabError, match="method: unknown method 'forward'"):
        model.tip_jacobian(solved.state, "forward")
    with pytest.raises(needlelab.NeedleLabError, match="epsilon_mm"):
        model.tip_jacobian(solved.state, epsilon_mm=0.0)


def test_the_example_controller_reaches_targets_a_straight_insertion_misses():
    example = load_example()
    grid = needlelab.Model(needlelab.load_phantom(GRID_WORST))
    for target in (1, 9, 12):
        for task in ("path", "point"):
            run = needlelab.ControlRun(grid, target, task, example.Proportional())
            assert run.run_to_end() == "goal", (target, task, run.message)
            assert run.history[-1]["err_mm"] <= 0.25
            straight = needlelab.ControlRun(grid, target, task, "none")
            straight.run_to_end()
            assert straight.stop_reason == "at-depth" and straight.history[-1]["err_mm"] > 1.0
    r = subprocess.run([sys.executable, str(EXAMPLE), "--target", "9"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[0].split()[:2] == ["Proportional:", "goal"], r.stdout
    # About 20 lines of law.
    text = EXAMPLE.read_text()
    law = text[text.index("class Proportional"):text.index("def main")].strip().splitlines()
    assert len(law) <= 22


def test_an_exception_in_step_stops_the_run_with_its_message(model):
    class Boom:
        def step(self, record):
            if record["step"] == 3:
                return {"insert": 1.0 / 0.0}
            return {"insert": 1.0}

    run = needlelab.ControlRun(model, 9, "point", Boom())
    assert run.run_to_end() == "controller-error"
    assert run.finished and len(run.history) == 4
    assert run.message.startswith("controller.step: ZeroDivisionError: float division by zero (")
    assert "test_python_controller.py:" in run.message and "in step)" in run.message
    last = run.history[-1]
    assert last["stop"] == "controller-error" and last["message"] == run.message
    np.testing.assert_array_equal(last["inputs"], run.history[2]["inputs"])  # no move
    assert "Traceback (most recent call last)" in run.controller_traceback
    again = run.step()  # stopped: it does not move again
    assert again["step"] == last["step"] and np.array_equal(again["inputs"], last["inputs"])
    # reset() starts it again, and the controller fails again at its step 3.
    run.reset()
    assert not run.finished and run.run_to_end() == "controller-error" and len(run.history) == 4


def test_an_exception_in_reset_stops_the_run_at_its_first_step(model):
    class BadReset:
        def reset(self, run):
            raise KeyError("calibration")

        def step(self, record):
            return {}

    run = needlelab.ControlRun(model, 9, "point", BadReset())
    assert run.run_to_end() == "controller-error"
    assert len(run.history) == 1 and run.message.startswith("controller.reset: KeyError: 'calibration'")


@pytest.mark.parametrize("answer,message", [
    ({"insrt": 1.0}, "unknown key 'insrt' (accepted: insert, base, template)"),
    ({"insert": 1.0, "base": math.nan}, "'base': nan, not a finite number"),
    ({"template": math.inf}, "'template': inf, not a finite number"),
    ({"base": "0.1"}, "'base': '0.1', not a number"),
    ({"base": True}, "'base': True, not a number"),
    (None, "returned None, not a dict of moves"),
    ([1.0, 0.0, 0.0], "returned [1.0, 0.0, 0.0], not a dict of moves"),
])
def test_a_bad_answer_stops_the_run_with_an_error_naming_it(model, answer, message):
    run = needlelab.ControlRun(model, 9, "point", Fixed(answer))
    assert run.run_to_end() == "controller-error"
    assert message in run.message, run.message
    assert len(run.history) == 1


def test_missing_keys_are_zero_and_numpy_numbers_are_numbers(model):
    run = needlelab.ControlRun(model, 9, "path", Fixed({"insert": np.float64(1.0), "template": np.int64(0)}))
    run.run_to_end()
    u0 = run.history[0]["inputs"] - run.history[0]["dx_applied"]
    for r in run.history:
        assert r["dx_applied"][1] == 0.0 and r["dx_applied"][2] == 0.0
        assert r["inputs"][1] == u0[1] and r["inputs"][2] == u0[2]


def test_the_moves_keep_the_runs_limits(model):
    # data: regulated to 0.5 mm per step; the workspace narrowed to 1.5 mm.
    run = needlelab.ControlRun(model, 1, "point", Fixed({"insert": 5.0, "base": 2.0, "template": -4.0}),
                               settings={"lateral_limit_mm": 1.5}, jacobian="data")
    first = run.step()
    assert first["insertion_clipped"] and first["regulated"]
    np.testing.assert_allclose(first["dx_applied"], [1.0, 0.25, -0.5], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(first["dx_raw"], [5.0, 2.0, -4.0])
    run.run_to_end()
    assert any(r["lateral_limited"] for r in run.history)
    assert all(abs(r["inputs"][1]) <= 1.5 + 1e-12 and abs(r["inputs"][2]) <= 1.5 + 1e-12 for r in run.history)
    assert run.stop_reason == "safety-abort"  # its stop tests: the tip passed the goal depth
    with pytest.raises(needlelab.NeedleLabError, match="min_stretch"):
        needlelab.ControlRun(model, 9, "point", Fixed({}), settings={"min_stretch": 0.9})
    # The bevel input is the built-in law's: refused rather than silently never turned.
    with pytest.raises(needlelab.NeedleLabError, match="controller.inputs: .*bevel"):
        needlelab.ControlRun(model, 9, "point", Fixed({}), settings={"inputs": "insert,bevel"})


def test_the_record_holds_what_a_law_needs(model):
    seen = []

    class Recorder:
        def step(self, record):
            seen.append(record)
            return {"insert": 1.0}

    run = needlelab.ControlRun(model, 9, "point", Recorder(),
                               settings={"sensor": "gaussian:0.5", "filter": "kalman", "max_steps": 5})
    run.run_to_end()
    assert len(seen) == len(run.history) == 5
    goal = run.plan["goal"]
    for n, (record, r) in enumerate(zip(seen, run.history)):
        assert record["step"] == n and record["task"] == "point"
        np.testing.assert_array_equal(record["estimate"], r["y"])
        np.testing.assert_array_equal(record["desired"], r["y_desired"])
        np.testing.assert_array_equal(record["error"], r["error"])
        np.testing.assert_array_equal(record["jacobian"], r["jacobian"])
        np.testing.assert_array_equal(record["goal"], [goal["x_mm"], goal["y_mm"], goal["slope"]])
        if n > 0:  # the latest measurement and covariance: the previous step's
            prev = run.history[n - 1]
            assert record["measured"] == prev["measured"]
            np.testing.assert_array_equal(record["measurement"], prev["y_meas"])
            np.testing.assert_array_equal(record["covariance"], prev["filter_covariance"])
            np.testing.assert_array_equal(record["inputs"], prev["inputs"])
    # A noisy sensor: the measurement is not the truth.
    assert not np.array_equal(seen[1]["measurement"], run.history[0]["y_after"])
    np.testing.assert_array_equal(seen[0]["kp"], [0.5, 1.0, 0.1])
    assert seen[0]["limits"]["max_insertion_step_mm"] == 1.0 and seen[0]["limits"]["max_steps"] == 5
    assert seen[0]["limits"]["regulate"] is False  # mech's settings


def test_a_controller_may_read_its_run_but_not_step_it(model):
    class Nosy:
        def reset(self, run):
            self.run = run
            self.goals = []

        def step(self, record):
            self.goals.append(self.run.plan["goal"]["x_mm"])
            self.run.step()

    law = Nosy()
    run = needlelab.ControlRun(model, 9, "point", law)
    assert run.run_to_end() == "controller-error"
    assert "ControlRun.step: called from the run's own controller" in run.message
    assert law.goals == [run.plan["goal"]["x_mm"]]
    with pytest.raises(TypeError, match="neither a controller name nor an object with step"):
        needlelab.ControlRun(model, 9, "point", object())


def test_python_controllers_in_two_threads_each_take_the_gil_back(model):
    expected = needlelab.ControlRun(model, 1, "path", PythonMech(model))
    expected.run_to_end()
    results = {}

    def work(k):
        run = needlelab.ControlRun(model, 1, "path", PythonMech(model))
        run.run_to_end()
        results[k] = run.history

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(2):
        assert len(results[k]) == len(expected.history)
        np.testing.assert_array_equal(results[k][-1]["inputs"], expected.history[-1]["inputs"])


def test_a_study_of_a_python_controller_equals_the_built_in_one(model, tmp_path):
    cli = needlelab.study(PHANTOM, targets=[9, 1], tasks=["point"], controllers=["mech"])
    s = needlelab.study(PHANTOM, out=tmp_path, controller=PythonMech(model), targets=[9, 1], tasks=["point"])
    assert [r["target"] for r in s.summary] == [r["target"] for r in cli.summary] == [1, 9]
    for a, b in zip(s.summary, cli.summary):
        assert a["controller"] == "PythonMech" and b["controller"] == "mech"
        assert a["steps"] == b["steps"] and a["stop_reason"] == b["stop_reason"] == "goal"
        assert abs(a["final_err_mm"] - b["final_err_mm"]) <= 1e-7
    assert (tmp_path / "summary.md").is_file() and (tmp_path / "runs" / "9_point_PythonMech.csv").is_file()
    bad = needlelab.study(controller=Fixed(ValueError("no")), targets=[1], tasks=["path"], label="broken")
    assert bad.summary[0]["stop_reason"] == "controller-error" and bad.summary[0]["controller"] == "broken"
    assert "ValueError: no" in bad.summary[0]["message"]
    with pytest.raises(needlelab.NeedleLabError, match="option 'samples' is not for a Python controller"):
        needlelab.study(controller=Fixed({}), samples=10)
    one = needlelab.study(controller=Fixed({"insert": 1.0}), targets=9, tasks="point")
    assert [(r["target"], r["task"], r["controller"]) for r in one.summary] == [(9, "point", "Fixed")]
    with pytest.raises(needlelab.NeedleLabError, match="built-in controllers are controllers="):
        needlelab.study(controller="mech")
    with pytest.raises(needlelab.NeedleLabError, match="target 99 is not in phantom"):
        needlelab.study(controller=Fixed({}), targets=[99])


def test_a_controller_that_keeps_its_run_is_collected_with_it(model):
    # run -> controller -> run: a cycle the garbage collector must see through ControlRun.
    law = PythonMech(model)
    run = needlelab.ControlRun(model, 1, "path", law)
    run.run_to_end()
    assert law.run is run
    gone = weakref.ref(law)
    del law, run
    gc.collect()
    assert gone() is None
    for _ in range(20):  # collections while runs are made, stepped and dropped
        needlelab.ControlRun(model, 1, "path", PythonMech(model)).step()
        gc.collect()
