# Bad input raises ValueError with the command line's one-line message (without its
# "flexid VERB: error: " prefix). A file the verb reads is named as given; a dict is named
# "experiment (dict)" or "track (dict)" in place of "FILE:LINE" (a dict track's rows: "row K").
import json
import re

import numpy as np
import pytest

import flexid
from conftest import LARGE, SHORT_EXPERIMENT, cli_error


def raises(call, *args, **kwargs):
    with pytest.raises(ValueError) as e:
        call(*args, **kwargs)
    return str(e.value)


def without_file(message):
    """'FILE:LINE: what' -> 'what'."""
    return re.sub(r"^.*?\.(yaml|csv)(:\d+)?: ", "", message)


def test_missing_files(tmp_path):
    missing = str(tmp_path / "none.yaml")
    assert raises(flexid.simulate, missing) == cli_error("simulate", missing)
    track = str(tmp_path / "none.csv")
    assert raises(flexid.identify, track) == cli_error("identify", track)
    assert raises(flexid.fit, str(LARGE / "experiment.yaml"), track) == cli_error("fit", LARGE / "experiment.yaml", track)
    video = str(tmp_path / "none.avi")
    assert raises(flexid.track, video) == cli_error("track", video)


@pytest.mark.parametrize("edit", [
    lambda e: e["beam"].update(lenght_m=e["beam"].pop("length_m")),  # a mistyped key
    lambda e: e["beam"].update(length_m=-0.4),                       # out of range
    lambda e: e["simulation"].update(step_s=float("nan")),          # NaN
    lambda e: e.update(plate_of_steel=1),                            # an unknown section
    lambda e: e["initial"].update(shape="bent"),                     # a bad choice
])
def test_bad_experiment_dicts(tmp_path, edit):
    exp = json.loads(json.dumps(SHORT_EXPERIMENT))
    edit(exp)
    message = raises(flexid.simulate, exp)
    assert message.startswith("experiment (dict): ")
    (tmp_path / "exp.yaml").write_text(json.dumps(exp).replace("NaN", ".nan"))
    assert message == "experiment (dict): " + without_file(cli_error("simulate", tmp_path / "exp.yaml"))


def test_bad_values_in_experiment_dicts():
    assert "keys must be strings" in raises(flexid.simulate, {1: 2})
    assert "'beam.length_m': a value of type object" in raises(flexid.simulate, {"beam": {"length_m": object()}})
    assert "must be a path" in raises(flexid.simulate, 3)


def track_dict(n=10):
    t = np.arange(n) / 100.0
    return {"frame": np.arange(n), "t_s": t, "x_m": 0.4 + 0 * t, "y_m": 0.01 * np.cos(20 * t), "quality": np.ones(n)}


def write_csv(path, track):
    names = list(track)
    path.write_text(",".join(names) + "\n" + "".join(",".join(repr(float(v)) for v in row) + "\n"
                                                    for row in zip(*(track[k] for k in names))))


@pytest.mark.parametrize("column", ["y_m", "quality"])
def test_track_dict_with_a_missing_column(tmp_path, column):
    track = track_dict()
    del track[column]
    message = raises(flexid.identify, track)
    write_csv(tmp_path / "track.csv", track)
    assert message == "track (dict): " + without_file(cli_error("identify", tmp_path / "track.csv"))


def test_track_dict_rows_are_checked_like_the_csv(tmp_path):
    track = track_dict()
    track["t_s"][3] = track["t_s"][2]
    message = raises(flexid.identify, track)
    write_csv(tmp_path / "track.csv", track)
    expected = cli_error("identify", tmp_path / "track.csv")
    assert expected.endswith(":5: t_s must increase")  # line 5 is row 3
    assert message == "track (dict) row 3: t_s must increase"


def test_track_dict_with_wrong_lengths_or_types():
    track = track_dict()
    track["y_m"] = track["y_m"][:9]
    assert raises(flexid.identify, track) == "track (dict): column 'y_m' has 9 values where 'frame' has 10"
    track = track_dict()
    track["y_m"] = np.ones((10, 2))
    assert raises(flexid.identify, track) == "track (dict): column 'y_m' must be a 1-D array of numbers"
    track["y_m"] = ["a"] * 10
    assert raises(flexid.identify, track) == "track (dict): column 'y_m' must be a 1-D array of numbers"


def test_options_out_of_range_say_what_the_command_line_says(short_track):
    exp = SHORT_EXPERIMENT
    cli_line = "must be a positive number (> 0), not '0'"
    assert raises(flexid.fit, exp, short_track, loss_scale=0) == "loss_scale: " + cli_line
    assert raises(flexid.track, str(LARGE / "large_release.avi"), fps=0) == "fps: " + cli_line
    assert raises(flexid.fit, exp, short_track, max_iterations=0).startswith("max_iterations: must be")
    assert raises(flexid.fit, exp, short_track, unknowns=["bta"]).startswith("unknowns: no unknown 'bta' (did you mean 'beta'?)")
    assert "'fit.loss' must be squared, huber or cauchy" in raises(flexid.fit, {**exp, "fit": {"loss": "l1"}}, short_track)
