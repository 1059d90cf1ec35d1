# flexid.run on a short synthetic clip (`flexid synth` of a 3 s experiment): it returns what it wrote
# in its folder, the same numbers as `flexid track` on the same clip, and raises like `flexid run`.
import json

import numpy as np
import pytest

import flexid
from conftest import LARGE, SHORT_EXPERIMENT, assert_same, cli, cli_error, load_json, read_csv


# 3 s (three cycles of the first mode, enough for identify) at 100 frames per second.
EXPERIMENT = {**SHORT_EXPERIMENT, "simulation": {**SHORT_EXPERIMENT["simulation"], "duration_s": 3.0}}


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    d = tmp_path_factory.mktemp("clip")
    (d / "exp.yaml").write_text(json.dumps(EXPERIMENT))
    cli("synth", d / "exp.yaml", "--calibration", LARGE / "calibration.yaml", "-o", d / "clip.avi",
        "--fps", 100, "--width", 400, "--height", 360, "--subframes", 1, "--supersample", 1)
    return d


def test_run_returns_its_files(tmp_path, clip):
    seen = []
    r = flexid.run(clip / "clip.avi", experiment=EXPERIMENT, calibration=LARGE / "calibration.yaml",
                   out=tmp_path / "out", progress=seen.append)
    assert seen == ["run", "track", "identify", "fit", "report", 1.0]
    out = tmp_path / "out"
    assert [s["name"] for s in r["stages"]] == ["track", "identify", "fit"]
    assert (out / "experiment.yaml").exists() and r["report"].endswith("report.html")
    assert_same(r["identify"], load_json(out / "identify.json"))
    fit = dict(r["fit"])
    trace = fit.pop("trace")
    assert_same(fit, load_json(out / "fit.json"))
    for name, a in read_csv(out / "trace.csv").items():
        np.testing.assert_array_equal(trace[name], a)
    cli("track", clip / "clip.avi", "--calibration", LARGE / "calibration.yaml", "-o", tmp_path / "track.csv")
    for name, a in read_csv(tmp_path / "track.csv").items():
        np.testing.assert_array_equal(r["track"][name], a)


def test_run_on_missing_footage_raises_like_the_command_line(tmp_path):
    args = dict(experiment=str(LARGE / "experiment.yaml"), calibration=str(LARGE / "calibration.yaml"))
    with pytest.raises(ValueError) as e:
        flexid.run(str(tmp_path / "none.avi"), out=str(tmp_path / "a"), **args)
    expected = cli_error("run", tmp_path / "none.avi", "--experiment", args["experiment"], "--calibration",
                         args["calibration"], "--out", tmp_path / "a")
    assert str(e.value) == expected
