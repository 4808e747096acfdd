"""hmco.Study, Study.plan(), hmco.keys(), the errors and the version: the CLI's, from Python."""
import os
import subprocess
import sys

import pytest

import hmco
from python_study_files import BETA10, REPO, SMALL, hmco_cli, needs_core, needs_exe


@needs_core
def test_engine_version_is_the_package_version():
    assert hmco.engine_version() == hmco.__version__
    assert hmco.study._core().git_commit


@needs_core
def test_study_from_file_with_overrides():
    study = hmco.Study.from_file(BETA10, set={"study.replicates": 20})
    assert (study.name, study.cells, study.replicates, study.runs) == ("joystick_beta10", 2, 20, 40)
    assert study.param_names == ["machine.theta"]
    assert 'replicates = 20' in study.config_toml


@needs_core
@needs_exe
def test_plan_is_hmco_plan():
    plan = hmco.Study.from_file(BETA10, set={"study.replicates": 7}).plan()
    cli = hmco_cli("plan", BETA10, "--set", "study.replicates=7")
    assert cli.returncode == 0, cli.stderr
    # The memory and disk available change from one moment to the next; every other line is the same.
    def steady(text):
        return [line for line in text.splitlines() if "available" not in line]
    assert steady(plan) == steady(cli.stdout)
    assert "runs: 14" in plan
    assert (plan.cells, plan.runs, plan.replicates) == (2, 14, 7)
    assert plan.env_steps_bound > 0 and plan.memory_bytes > 0 and plan.disk_bytes > 0


@needs_core
@needs_exe
def test_keys_are_hmco_keys():
    rows = hmco.keys()
    assert {"key", "type", "unit", "default", "allowed", "meaning"} == set(rows[0])
    cell = lambda text: text.replace("|", "\\|")  # noqa: E731  (how the Markdown table escapes)
    md = "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n" + "".join(
        f"| `{r['key']}` | {r['type']} | {cell(r['unit'])} | `{r['default']}` | {cell(r['allowed'])} | "
        f"{cell(r['meaning'])} |\n"
        for r in rows)
    cli = hmco_cli("keys")
    assert cli.returncode == 0
    assert md == cli.stdout
    gamma = next(r for r in rows if r["key"] == "learning.gamma")
    assert gamma["allowed"] == "[0, 1)" and gamma["type"] == "float" and gamma["unit"] == ""
    dt = next(r for r in rows if r["key"] == "scenario.dt")
    assert dt["unit"] == "s"


@needs_core
@needs_exe
@pytest.mark.parametrize("key,value,cli_value", [
    ("learning.gamma", 1.5, "1.5"),
    ("scenario.start", "sideways", "sideways"),
    ("agents.machine.sigma", -1, "-1"),
    ("learning.no_such_key", 1, "1"),
])
def test_config_errors_are_the_clis(tmp_path, key, value, cli_value):
    with pytest.raises(hmco.ConfigError) as caught:
        hmco.Study.from_file(BETA10, set={key: value})
    cli = hmco_cli("run", BETA10, "--set", f"{key}={cli_value}", "-q", "-o", tmp_path / "x.h5")
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"hmco run: {caught.value}"
    assert caught.value.key == key
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, hmco.UsageError)
    assert not (tmp_path / "x.h5").exists()


@needs_core
def test_dict_study_validates_like_a_file():
    bad = dict(SMALL, learning=dict(SMALL["learning"], gamma=1.5))
    with pytest.raises(hmco.ConfigError, match=r"^config: learning.gamma = 1.5 is out of range: allowed \[0, 1\)$"):
        hmco.Study(bad)
    with pytest.raises(hmco.ConfigError) as caught:
        hmco.Study({"scenario": {"kind": "joystick"}}, seed=-1)
    assert caught.value.key == "study.seed"
    with pytest.raises(TypeError, match="scenario.twist_deg"):
        hmco.Study({"scenario": {"kind": "joystick", "twist_deg": object()}})
    study = hmco.Study({"scenario": {"kind": "joystick", "twist_deg": 50}},
                       set={'sweep."scenario.start"': ["fixed", "random"]})
    assert (study.name, study.cells) == ("study", 2)


def test_import_without_the_native_module(tmp_path):
    # The package's Python files alone: loading works, running says how to build the module.
    pkg = tmp_path / "hmco"
    src = os.path.join(REPO, "analysis", "python", "hmco")
    for dirpath, _, files in os.walk(src):
        for name in files:
            if name.endswith(".py"):
                rel = os.path.relpath(os.path.join(dirpath, name), src)
                os.makedirs(pkg / os.path.dirname(rel), exist_ok=True)
                with open(os.path.join(dirpath, name), "rb") as f:
                    (pkg / rel).write_bytes(f.read())
    script = ("import hmco\n"
              "assert callable(hmco.load) and hmco.__version__\n"
              "assert not hmco.native_available()\n"
              "for call in (hmco.keys, lambda: hmco.run({}), lambda: hmco.Study('x.toml')):\n"
              "    try:\n"
              "        call()\n"
              "    except ImportError as e:\n"
              "        assert 'pybind11-dev' in str(e), e\n"
              "    else:\n"
              "        raise AssertionError('no ImportError')\n"
              "print('ok')\n")
    env = {k: v for k, v in os.environ.items() if k != "HMCO_CORE"}
    env["PYTHONPATH"] = str(tmp_path)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr
