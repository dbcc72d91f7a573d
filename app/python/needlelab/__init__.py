"""NeedleLab from Python: phantoms, the needle-in-tissue model, control runs and studies.

    import needlelab
    model = needlelab.Model(needlelab.load_phantom(needlelab.default_phantom()))
    print(model.solve(69.0, base_y_mm=2.0, template_y_mm=-1.0).tip)

The numbers are the command line's and the window's (the same compiled core). Errors are
raised as needlelab.NeedleLabError (a ValueError) with the command line's messages.
"""

import csv
import os
import tempfile

from ._needlelab import (  # noqa: F401  (the public API)
    ControlRun,
    Model,
    NeedleLabError,
    Phantom,
    SolveResult,
    State,
    __version__,
    default_phantom,
    layer_fields,
    load_phantom,
    save_phantom,
    step_fields,
)
from . import _needlelab

__all__ = [
    "ControlRun", "Model", "NeedleLabError", "Phantom", "SolveResult", "State", "StudyResult",
    "default_phantom", "layer_fields", "load_phantom", "save_phantom", "run_cli", "step_fields",
    "study", "__version__",
]

def run_cli(*args):
    """Runs a needlelab command in this process: returns (status, stdout, stderr)."""
    return _needlelab._run_cli([str(a) for a in args])


def _option_args(options):
    """study()'s keyword options as the CLI's: targets=[1, 2] is --targets 1,2; a True flag
    is the bare option; set={"key": value} is one --set KEY=VALUE each."""
    args = []
    for name, value in options.items():
        option = "--" + name.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            args.append(option)
        elif name == "set":
            for key, v in dict(value).items():
                args += ["--set", f"{key}={v}"]
        elif isinstance(value, (list, tuple)):
            args += [option, ",".join(str(v) for v in value)]
        else:
            args += [option, str(value)]
    return args


def _column_type(values):
    """int if every non-empty value of a CSV column is an integer, float if every one is a
    number, else str (an empty cell of a numeric column reads as None)."""
    present = [v for v in values if v != ""]
    for kind in (int, float):
        try:
            for v in present:
                kind(v)
            return kind
        except ValueError:
            pass
    return str


def _read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return []
    types = {k: _column_type([r[k] for r in rows]) for k in rows[0]}
    return [{k: (None if v == "" and types[k] is not str else types[k](v)) for k, v in r.items()}
            for r in rows]


def _cli_message(err):
    """The CLI's error without its program prefix and --help hint."""
    lines = [ln for ln in err.strip().splitlines() if not ln.startswith("Try 'needlelab")]
    message = "\n".join(lines)
    return message[len("needlelab: "):] if message.startswith("needlelab: ") else message


class StudyResult:
    """What study() returns: the summary rows (summary.csv), the Monte-Carlo sample rows
    (samples.csv; empty for the paper's study), the CLI's printed report, and the output
    directory when one was given."""

    def __init__(self, summary, samples, report, out):
        self.summary = summary
        self.samples = samples
        self.report = report
        self.out = out

    def __repr__(self):
        return f"<needlelab.StudyResult: {len(self.summary)} summary rows, {len(self.samples)} samples>"


_CONTROLLER_STUDY_OPTIONS = ("targets", "tasks", "set", "jacobian", "label")


def _controller_study(phantom, out, controller, options):
    """study() of a Python controller: every target x task in this thread, one run at a time."""
    if isinstance(controller, str):
        raise NeedleLabError(f"controller: '{controller}' is a name; built-in controllers are controllers=[...]")
    unknown = [k for k in options if k not in _CONTROLLER_STUDY_OPTIONS]
    if unknown:
        raise NeedleLabError(f"study(controller=...): option '{unknown[0]}' is not for a Python controller "
                             f"(accepted: {', '.join(_CONTROLLER_STUDY_OPTIONS)})")
    if isinstance(phantom, Phantom):
        model = Model(phantom)
    else:
        model = Model(load_phantom(os.fspath(phantom) if phantom is not None else default_phantom()))
    tasks = options.get("tasks", ["path", "point"])
    targets = options.get("targets") or []
    targets = [targets] if isinstance(targets, int) else targets
    tasks = [tasks] if isinstance(tasks, str) else tasks
    settings = {str(k): str(v) for k, v in dict(options.get("set") or {}).items()}
    with tempfile.TemporaryDirectory(prefix="needlelab-study-") as scratch:
        directory = os.fspath(out) if out is not None else os.path.join(scratch, "study")
        _needlelab._controller_study(model, controller, [int(t) for t in targets], [str(t) for t in tasks],
                                     str(options.get("jacobian", "mech")), settings, options.get("label"),
                                     directory)
        return StudyResult(summary=_read_rows(os.path.join(directory, "summary.csv")), samples=[],
                           report="", out=directory if out is not None else None)


def study(phantom=None, out=None, controller=None, **options):
    """The study, as `needlelab study`: every option of the CLI as a keyword (targets=[9],
    controllers=["data", "mech+50"], samples=1000, vary="mu:0.3", sensor="gaussian:0.5",
    jobs=2, ...). `phantom` is a path or a Phantom (default: the bundled prostate phantom).
    The files are written to `out` if given (else to a directory removed afterwards). The GIL
    is released while it runs. Raises NeedleLabError with the CLI's message.

    With `controller=obj` (a controller of your own, as ControlRun takes it) it runs that
    controller on every target (or `targets`) x task (`tasks`, default path and point), one
    run after another in this thread (the controller needs the GIL), with the Jacobian,
    sensor, filter and limits of the built-in `jacobian` (default "mech") and the settings
    `set`; the summary rows and files are the CLI's, the controller column its `label`."""
    if controller is not None:
        return _controller_study(phantom, out, controller, options)
    with tempfile.TemporaryDirectory(prefix="needlelab-study-") as scratch:
        args = ["study", "--quiet"]
        if isinstance(phantom, Phantom):
            path = os.path.join(scratch, "phantom.json")
            save_phantom(phantom, path)
            args += ["--phantom", path]
        elif phantom is not None:
            args += ["--phantom", os.fspath(phantom)]
        directory = os.fspath(out) if out is not None else os.path.join(scratch, "study")
        args += ["--out", directory] + _option_args(options)
        status, report, err = run_cli(*args)
        if status != 0:
            raise NeedleLabError(_cli_message(err))
        # A Monte-Carlo study writes samples.csv (and a shard no summary.csv); a reused `out`
        # may hold an earlier study's files, so only what this one wrote is read.
        campaign = options.get("samples") is not None
        sharded = campaign and str(options.get("shard", "0/1")).split("/")[-1] != "1"
        summary_csv = os.path.join(directory, "summary.csv")
        samples_csv = os.path.join(directory, "samples.csv")
        return StudyResult(
            summary=[] if sharded else _read_rows(summary_csv),
            samples=_read_rows(samples_csv) if campaign else [],
            report=report,
            out=directory if out is not None else None,
        )
