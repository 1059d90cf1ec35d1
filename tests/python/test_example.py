# docs/python.md's example, run as written (from the source tree's videos/, the figure into a temporary
# folder), and its fit compared with `flexid fit` on the command line's track of the same clip.
import os
import re

import flexid
from conftest import LARGE, SOURCE, assert_same, cli, load_json


def test_the_documented_example_runs(tmp_path, large_cli, capsys):
    text = (SOURCE / "docs" / "python.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    code = code.replace('"videos/', f'"{SOURCE}/videos/')
    os.chdir(tmp_path)
    scope = {}
    exec(compile(code, "docs/python.md", "exec"), scope)
    assert (tmp_path / "fit.png").stat().st_size > 10000
    assert "trusted True" in capsys.readouterr().out
    cli("fit", LARGE / "experiment.yaml", large_cli / "track.csv", "-o", tmp_path / "fit.json")
    fit = dict(scope["fit"])
    fit.pop("trace")
    assert_same(fit, load_json(tmp_path / "fit.json"), skip=("seconds", "report"))
    assert abs(fit["youngs_modulus_pa"] / 2.0e11 - 1) < 0.01  # the clip's true E (videos/README.md)
    assert isinstance(scope["modes"]["modes"][0]["f_hz"], float)
    assert flexid.__version__
