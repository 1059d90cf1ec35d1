# Shared inputs of the Python module's tests: the built flexid binary (FLEXID_BINARY), the source tree
# (FLEXID_SOURCE_DIR), and what the command line writes for the bundled large-release clip.
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE = pathlib.Path(os.environ.get("FLEXID_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("FLEXID_BINARY", str(SOURCE / "build" / "release" / "apps" / "flexid"))
LARGE = SOURCE / "videos" / "large_release"

# A short beam experiment (1 s of the large release's wire at the true E and alpha): fast to simulate and fit.
SHORT_EXPERIMENT = {
    "description": "1 s of the large release",
    "beam": {"length_m": 0.4, "cross_section": {"shape": "circle", "diameter_m": 0.001},
             "density_kg_m3": 7850, "youngs_modulus_pa": 2.0e11, "elements": 4},
    "tip_body": {"mass_kg": 0.02, "com_offset_m": [0.0, 0.0], "inertia_kg_m2": 0.0},
    "gravity_m_s2": 9.81,
    "damping": {"alpha_per_s": 0.5, "beta_s": 0.0},
    "initial": {"shape": "straight"},
    "simulation": {"duration_s": 1.0, "step_s": 2.0e-3, "spectral_radius": 0.5},
}


def cli(*args, check=True):
    """Runs the flexid binary; returns (exit code, stdout, stderr)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode not in (0, 3):
        raise AssertionError(f"flexid {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The one-line message of a failing command, without its 'flexid VERB: error: ' prefix."""
    code, _, err = cli(*args, check=False)
    assert code == 2, err
    line = err.strip().splitlines()[-1]
    return line.split(": error: ", 1)[1]


def read_csv(path):
    """A CSV of numbers as {column: float64 array}, empty cells as NaN."""
    lines = pathlib.Path(path).read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(c) if c else np.nan for c in line.split(",")] for line in lines[1:] if line]
    table = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: table[:, k] for k, n in enumerate(names)}


def assert_same(python, stored, path="", skip=("seconds",)):
    """A module result equals the JSON the command line wrote: dicts key by key, arrays element by
    element (NaN where JSON has null), numbers exactly (JSON keeps every double's shortest exact form).
    Keys naming wall-clock times are skipped."""
    if isinstance(stored, dict):
        assert isinstance(python, dict), path
        assert set(python) == set(stored), path
        for k in stored:
            if any(s in k for s in skip):
                continue
            assert_same(python[k], stored[k], f"{path}.{k}", skip)
    elif isinstance(python, np.ndarray):
        expected = np.array([np.nan if v is None else v for v in np.ravel(stored)], dtype=float)
        assert python.dtype == np.float64, path
        assert python.shape == np.array(stored, dtype=object).shape, path
        np.testing.assert_array_equal(python.ravel(), expected, err_msg=path)
    elif isinstance(stored, list):
        assert isinstance(python, list) and len(python) == len(stored), path
        for k, (a, b) in enumerate(zip(python, stored)):
            assert_same(a, b, f"{path}[{k}]", skip)
    elif stored is None:
        assert python is None or (isinstance(python, float) and np.isnan(python)), path
    else:
        assert python == stored and type(python) is type(stored), f"{path}: {python!r} != {stored!r}"


@pytest.fixture(scope="session")
def large_cli(tmp_path_factory):
    """The command line's track.csv, identify.json, fit.json and trace.csv of the large-release clip."""
    d = tmp_path_factory.mktemp("large_cli")
    cli("track", LARGE / "large_release.avi", "--calibration", LARGE / "calibration.yaml", "-o", d / "track.csv")
    cli("identify", d / "track.csv", "--experiment", LARGE / "experiment.yaml", "-o", d / "identify.json")
    return d


@pytest.fixture
def short_track():
    """A track dict from the module's simulation of SHORT_EXPERIMENT at 500 frames per second."""
    import flexid
    sim = flexid.simulate(SHORT_EXPERIMENT)
    n = sim["t_s"].size
    return {"frame": np.arange(n, dtype=float), "t_s": sim["t_s"], "x_m": sim["x_m"], "y_m": sim["y_m"],
            "quality": np.ones(n)}


def load_json(path):
    return json.loads(pathlib.Path(path).read_text())
