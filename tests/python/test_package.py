"""The Python package (`import doublet`, python/) against the command line on the same files.

Run by tests/suite/python_package.rs with DOUBLET (the built binary) and the repository as the
working directory, in the venv that .ci/run makes (pip install ./python). Every value is
compared to what `doublet export/run/fit/flutter/aero --json` writes for the same scenario:
the package and the binary share the library, so they must agree to round-off (1e-12), names
and units exactly.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import doublet

REPO = Path(__file__).resolve().parents[2]
BACT = REPO / "scenarios" / "bact_section_gust.toml"
GOLAND = REPO / "scenarios" / "goland_flutter.toml"
BINARY = os.environ.get("DOUBLET", str(REPO / "target" / "release" / "doublet"))


def cli(*args, cwd=None):
    """Runs the binary, returns stdout; fails the test with its stderr."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return p.stdout


def close(a, b, rtol=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(np.max(np.abs(b), initial=0.0), 1e-300)
    assert np.max(np.abs(a - b), initial=0.0) <= rtol * scale, np.max(np.abs(a - b))


def slow_copy(tmp_path, factor=40):
    """The BACT scenario with a run `factor` times longer (for the GIL and Ctrl-C tests)."""
    text = BACT.read_text().replace("duration = 1.5", f"duration = {1.5 * factor}")
    assert text != BACT.read_text()
    path = tmp_path / "bact_long.toml"
    path.write_text(text)
    # The scenario's file references (none today) would resolve next to the copy.
    return path


def test_state_space_equals_export(tmp_path):
    case = doublet.load(BACT)
    ss = case.state_space()
    cli("export", BACT, "--format", "json", "--out", tmp_path)
    model = json.loads((tmp_path / "model.json").read_text())
    for key in ("A", "B", "C", "D"):
        close(getattr(ss, key), model[key])
    assert ss.states == model["states"]
    assert ss.inputs == model["inputs"]
    assert ss.outputs == model["outputs"]
    assert ss.units == model["units"]
    assert ss.A.shape == (len(ss.states), len(ss.states))
    assert ss.D.shape == (len(ss.outputs), len(ss.inputs))


def test_run_equals_timeseries(tmp_path):
    case = doublet.load(BACT)
    result = case.run()
    cli("run", BACT, "--out", tmp_path)
    with open(tmp_path / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    close(result["time"], values[:, 0])
    names = list(result["inputs"]) + list(result["outputs"])
    assert header[1:] == names
    for i, name in enumerate(names, start=1):
        signal_values = result["inputs"].get(name, result["outputs"].get(name))
        close(signal_values, values[:, i])
    # No files without `out`; with it, the run's files.
    out = tmp_path / "python_run"
    case.run(out=out)
    for name in ("model.json", "timeseries.csv", "summary.json", "run.mcap"):
        assert (out / name).is_file(), name


def test_fit_flutter_and_aero_equal_the_cli():
    case = doublet.load(BACT)
    fit = case.fit()
    reference = json.loads(cli("fit", BACT, "--json", "--no-files"))
    assert fit["method"] == reference["method"] == "roger"
    assert fit["rows"] == reference["rows"] and fit["columns"] == reference["columns"]
    close(fit["k"], reference["k"])
    close(fit["lags"], reference["lags"])
    assert fit["error"]["max_rel"] == reference["error"]["max_rel"]

    goland = doublet.load(GOLAND)
    flutter = goland.flutter()
    reference = json.loads(cli("flutter", GOLAND, "--json", "--no-files"))
    assert flutter["flutter_speed"] == reference["flutter_speed"]
    assert flutter["method"] == reference["method"]

    aero = case.aero()
    reference = json.loads(cli("aero", BACT, "--json", "--no-files"))
    close(aero["k"], [r["k"] for r in reference["results"]])
    for name, mode in aero["modes"].items():
        expected = np.array([complex(*r["modes"][name]["CL"]) for r in reference["results"]])
        assert np.max(np.abs(mode["CL"] - expected)) <= 1e-12 * np.max(np.abs(expected))
    assert aero["report"]["results"][0]["modes"].keys() == aero["modes"].keys()


def test_with_values_is_the_sweep_case(tmp_path):
    case = doublet.load(BACT).with_values({"flight.airspeed": 120.0, "gust.gradient": 40.0})
    ss = case.state_space()
    # The same values written into the file by hand.
    text = BACT.read_text()
    text = text.replace("airspeed = ", "airspeed = 120.0 #", 1).replace("gradient = ", "gradient = 40.0 #", 1)
    path = tmp_path / "bact_120.toml"
    path.write_text(text)
    cli("export", path, "--format", "json", "--out", tmp_path)
    model = json.loads((tmp_path / "model.json").read_text())
    close(ss.A, model["A"])
    close(ss.B, model["B"])
    assert ss.model["flight"]["airspeed"] == 120.0


def test_errors_are_python_exceptions(tmp_path):
    with pytest.raises(doublet.ScenarioError) as e:
        doublet.load(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value) and isinstance(e.value, ValueError)
    bad = tmp_path / "bad.toml"
    bad.write_text(BACT.read_text().replace("[simulation]\nduration = 1.5", "[simulation]\nduration = -1"))
    with pytest.raises(doublet.ScenarioError) as e:
        doublet.load(bad)
    cli_message = subprocess.run([BINARY, "run", bad], capture_output=True, text=True).stderr
    assert "simulation.duration" in str(e.value) and str(e.value) in cli_message
    case = doublet.load(BACT)
    with pytest.raises(doublet.ScenarioError, match="`gust.gradient`.*out of range"):
        case.with_values({"gust.gradient": 500.0})
    with pytest.raises(doublet.ScenarioError, match="not a sweep parameter; allowed"):
        case.with_values({"flight.speed": 1.0})
    # A computation the scenario has no table for: an exception, not a crash.
    with pytest.raises(doublet.ComputationError, match="flutter"):
        case.flutter()


def test_to_control_names_and_missing_package(monkeypatch):
    ss = doublet.load(BACT).state_space()
    control = pytest.importorskip("control")
    sys_ = ss.to_control()
    assert isinstance(sys_, control.StateSpace)
    assert list(sys_.input_labels) == [doublet.StateSpace.control_name(n) for n in ss.inputs]
    assert list(sys_.output_labels) == [n.replace(".", "_") for n in ss.outputs]
    assert list(sys_.state_labels) == [n.replace(".", "_") for n in ss.states]
    np.testing.assert_array_equal(sys_.A, ss.A)
    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.raises(ImportError, match="pip install control"):
        ss.to_control()


def test_the_gil_is_released_during_a_run(tmp_path):
    case = doublet.load(slow_copy(tmp_path))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    start = time.perf_counter()
    case.run()
    elapsed = time.perf_counter() - start
    done.set()
    thread.join()
    during = [t for t in ticks if start <= t <= start + elapsed]
    # With the GIL held the thread could not tick at all during the call; released, it ticks
    # about every ms (at least a tenth of that on a loaded machine).
    assert elapsed > 0.2, f"the run took {elapsed:.3f} s: too short to tell"
    assert len(during) >= 0.1 * elapsed / 0.001, (len(during), elapsed)


def test_ctrl_c_interrupts_a_run(tmp_path):
    case = doublet.load(slow_copy(tmp_path, factor=400))
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        case.run()
    assert time.perf_counter() - start < 5.0


def test_docstrings_and_stubs():
    assert "ScenarioError" in doublet.load.__doc__
    assert "python-control" in doublet.StateSpace.to_control.__doc__
    package = Path(doublet.__file__).parent
    assert (package / "py.typed").is_file() and (package / "_doublet.pyi").is_file()
