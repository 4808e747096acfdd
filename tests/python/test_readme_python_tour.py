"""The README's Python tour (between <!-- example: python-tour --> and <!-- /example -->) runs as
written against a small result file with the same sweep (start: fixed, random)."""
import contextlib
import io
import os
import re

import hmco_testfiles

README = os.path.join(os.path.dirname(__file__), "..", "..", "README.md")
SHIPPED = "results/joystick_beta10.h5"


def _tour() -> str:
    with open(README, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"<!-- example: python-tour -->\s*```python\n(.*?)```\s*<!-- /example -->", text, re.S)
    assert m, "README.md lacks the python-tour example block"
    return m.group(1)


def test_the_readme_python_tour_runs(tmp_path, monkeypatch):
    import xarray as xr

    code = _tour()
    assert SHIPPED in code
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code.replace(SHIPPED, hmco_testfiles.golden("joystick_tiny")), "README.md", "exec"), {})
    printed = out.getvalue()
    assert "fixed" in printed and "random" in printed, printed
    with xr.open_dataset(tmp_path / "first10.nc") as saved:
        assert saved.sizes["run"] == 10 and saved.hmco.config["study"]["name"] == "joystick_tiny"
