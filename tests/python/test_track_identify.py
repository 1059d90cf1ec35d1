# flexid.track and flexid.identify against `flexid track` and `flexid identify` on the bundled
# large-release clip: the same TRACK.csv numbers (the module parses the text the verb writes) and the
# same ID.json (JSON keeps every double exactly).
import numpy as np

import flexid
from conftest import LARGE, assert_same, load_json, read_csv


def test_track_matches_the_command_line(large_cli):
    stored = read_csv(large_cli / "track.csv")
    seen = []
    track = flexid.track(LARGE / "large_release.avi", calibration=LARGE / "calibration.yaml", progress=seen.append)
    # The stage, then the fraction of frames done every 50 frames, then 1 at the end.
    assert seen[0] == "track" and seen[-1] == 1.0
    fractions = seen[1:]
    assert len(fractions) >= 20 and all(0 < a <= b <= 1 for a, b in zip(fractions, fractions[1:]))
    assert list(track) == ["frame", "t_s", "u_px", "v_px", "x_m", "y_m", "quality", "repeated"] == list(stored)
    assert not track["repeated"].any()  # every frame of the sample is its own (rendered with noise)
    for name, a in track.items():
        assert a.dtype == np.float64 and a.shape == (1000,), name
        np.testing.assert_array_equal(a, stored[name], err_msg=name)


def test_identify_path_and_dict_match_the_command_line(large_cli):
    stored = load_json(large_cli / "identify.json")
    by_path = flexid.identify(str(large_cli / "track.csv"), experiment=str(LARGE / "experiment.yaml"))
    assert_same(by_path, stored)
    by_dict = flexid.identify(read_csv(large_cli / "track.csv"), experiment=LARGE / "experiment.yaml")
    assert_same(by_dict, stored)
    assert isinstance(by_path["modes"], list) and by_path["modes"][0]["f_hz"] > 0
    assert by_path["trusted"] is True


def test_identify_without_experiment_has_no_modulus(large_cli):
    r = flexid.identify(large_cli / "track.csv", signal="x_m")
    assert "youngs_modulus" not in r and r["signal"] == "x_m"
