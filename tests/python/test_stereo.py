# Two cameras from Python: flexid.track([LEFT, RIGHT], ...) on the bundled stereo plate pair returns
# what `flexid track LEFT RIGHT` writes, and the mismatches raise with the command line's message.
import numpy as np
import pytest

import flexid
from conftest import SOURCE, cli, cli_error, read_csv

PAIR = SOURCE / "videos" / "plate_stereo"
LEFT, RIGHT, STEREO = PAIR / "left.avi", PAIR / "right.avi", PAIR / "calibration.yaml"


def test_track_of_a_pair_is_the_command_lines(tmp_path):
    track = flexid.track((LEFT, RIGHT), calibration=STEREO, target_diameter_m=0.02)
    cli("track", LEFT, RIGHT, "--calibration", STEREO, "--target-diameter-m", 0.02, "-o", tmp_path / "t.csv")
    stored = read_csv(tmp_path / "t.csv")
    assert set(track) == set(stored)
    for name, a in stored.items():
        np.testing.assert_array_equal(track[name], a, err_msg=name)
    assert np.isfinite(track["z_m"]).all()


def test_pair_mismatches_raise_like_the_command_line(tmp_path):
    with pytest.raises(ValueError) as e:
        flexid.track([LEFT], calibration=STEREO)
    assert "holds two" in str(e.value)
    with pytest.raises(ValueError) as e:
        flexid.track(LEFT, calibration=STEREO, target_ring=0.2)
    assert str(e.value) == cli_error("track", LEFT, "--calibration", STEREO, "--target-ring", 0.2)
    one = SOURCE / "videos" / "plate" / "calibration.yaml"
    args = dict(experiment=PAIR / "experiment.yaml", calibration=one, out=tmp_path / "out")
    with pytest.raises(ValueError) as e:
        flexid.run([LEFT, RIGHT], **args)
    assert str(e.value) == cli_error("run", LEFT, RIGHT, "--experiment", args["experiment"], "--calibration", one,
                                     "--out", tmp_path / "out")
    assert not (tmp_path / "out").exists()
