# flexid.fit against `flexid fit` on the same short experiment and track: FIT.json's numbers exactly
# (the same deterministic computation; JSON keeps doubles exactly) and TRACE.csv's to the digit.
import json

import numpy as np
import pytest

import flexid
from conftest import SHORT_EXPERIMENT, assert_same, cli, load_json, read_csv

SKIP = ("seconds", "report")  # wall-clock times (report: the summary text quotes them)


def start_experiment():
    """SHORT_EXPERIMENT as a user would start it: E a handbook guess, no damping."""
    exp = json.loads(json.dumps(SHORT_EXPERIMENT))
    exp["beam"]["youngs_modulus_pa"] = 1.9e11
    exp["damping"]["alpha_per_s"] = 0.0
    return exp


def write_track(path, track):
    names = list(track)
    rows = zip(*(track[n] for n in names))
    path.write_text(",".join(names) + "\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows))


def test_fit_matches_the_command_line(tmp_path, short_track):
    exp = start_experiment()
    (tmp_path / "exp.yaml").write_text(json.dumps(exp))
    write_track(tmp_path / "track.csv", short_track)
    cli("fit", tmp_path / "exp.yaml", tmp_path / "track.csv", "-o", tmp_path / "fit.json", "--trace", tmp_path / "trace.csv")
    seen = []
    r = flexid.fit(exp, short_track, progress=seen.append)
    assert seen == ["fit", 1.0]
    trace = r.pop("trace")
    assert_same(r, load_json(tmp_path / "fit.json"), skip=SKIP)
    stored = read_csv(tmp_path / "trace.csv")
    assert list(trace) == list(stored) == ["t_s", "x_m", "y_m", "x_fit_m", "y_fit_m"]
    for name in stored:
        assert trace[name].dtype == np.float64 and trace[name].shape == (501,)
        np.testing.assert_array_equal(trace[name], stored[name], err_msg=name)
    # The truth the track was simulated with, found again (the track is noise-free).
    assert abs(r["youngs_modulus_pa"] / 2.0e11 - 1) < 1e-3 and abs(r["alpha_per_s"] / 0.5 - 1) < 1e-2


def test_an_untrusted_fit_is_returned_with_a_warning(short_track):
    with pytest.warns(flexid.UntrustedResultWarning, match="untrusted result: the fit did not converge"):
        r = flexid.fit(start_experiment(), short_track, max_iterations=1, estimates=False)
    assert r["trusted"] is False and "Maximum number of iterations" in r["termination"]
    assert r["untrusted_reason"]
