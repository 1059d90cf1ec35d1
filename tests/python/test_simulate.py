# flexid.simulate against `flexid simulate` on the same experiment: SIM.csv's numbers to their
# printing precision (t_s %.6f, positions %.9e: 10 significant digits, velocities %.6e: 7).
import json

import numpy as np

import flexid
from conftest import SHORT_EXPERIMENT, cli, read_csv


def test_simulate_dict_matches_the_command_line(tmp_path):
    exp = tmp_path / "exp.yaml"
    exp.write_text(json.dumps(SHORT_EXPERIMENT))  # JSON is YAML
    cli("simulate", exp, "-o", tmp_path / "sim.csv")
    stored = read_csv(tmp_path / "sim.csv")
    sim = flexid.simulate(SHORT_EXPERIMENT)
    assert list(sim) == ["t_s", "x_m", "y_m", "vx_m_s", "vy_m_s"] == list(stored)
    n = stored["t_s"].size
    assert n == 501  # 1 s at 2 ms, and t = 0
    for name, a in sim.items():
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
    np.testing.assert_allclose(sim["t_s"], stored["t_s"], rtol=0, atol=5.1e-7)
    for name in ("x_m", "y_m"):
        np.testing.assert_allclose(sim[name], stored[name], rtol=5.1e-10, atol=1e-300)
    for name in ("vx_m_s", "vy_m_s"):
        np.testing.assert_allclose(sim[name], stored[name], rtol=5.1e-7, atol=1e-300)


def test_simulate_path_equals_simulate_dict(tmp_path):
    exp = tmp_path / "exp.yaml"
    exp.write_text(json.dumps(SHORT_EXPERIMENT))
    a, b = flexid.simulate(str(exp)), flexid.simulate(SHORT_EXPERIMENT)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])  # the same reader, the same numbers


def test_simulate_reports_progress():
    seen = []
    flexid.simulate(SHORT_EXPERIMENT, progress=seen.append)
    assert seen == ["simulate", 1.0]
