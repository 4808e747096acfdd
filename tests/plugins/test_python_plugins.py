"""hmco in Python with scenario plugins (studies/cli/plugins.hpp): plugins= on hmco.Study,
hmco.run and hmco.keys, HMCO_PLUGINS, refusals as hmco.UsageError naming the path, and hmco.load,
hmco.summary and the figures of a plugin's file without the plugin.

The scenario registry is read once per process, so every case that loads the native module runs
in a fresh interpreter (`python`, below); this process itself never loads it. ctest
(tests/plugins/CMakeLists.txt) sets HMCO_CORE, HMCO_EXE and HMCO_TEST_PLUGINS (the folder of the
built plugins); a case whose input is not set skips.
"""
import json
import os
import subprocess
import sys
import textwrap

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))

CORE = os.environ.get("HMCO_CORE", "")
EXE = os.environ.get("HMCO_EXE", "")
PLUGINS = os.environ.get("HMCO_TEST_PLUGINS", "")
BANDIT = os.path.join(PLUGINS, "libhmco_bandit.so")
REACH = os.path.join(PLUGINS, "libhmco_reach.so")
BANDIT_TOML = os.path.join(HERE, "data", "bandit.toml")
REACH_TOML = os.path.join(REPO, "examples", "scenarios", "reach", "reach.toml")
SMALL = {"study.replicates": 4, "learning.max_updates": 6, "learning.n_max": 60}

needs_core = pytest.mark.skipif(not (os.path.isfile(CORE) and os.path.isfile(BANDIT)),
                                reason="HMCO_CORE and HMCO_TEST_PLUGINS are not set; ctest sets them")
needs_exe = pytest.mark.skipif(not (os.path.isfile(EXE) and os.path.isfile(REACH)),
                               reason="HMCO_EXE and HMCO_TEST_PLUGINS are not set; ctest sets them")


def python(code, **env):
    """Runs `code` in a fresh interpreter (HMCO_PLUGINS only as given); returns the JSON it prints last."""
    environment = {k: v for k, v in os.environ.items() if k != "HMCO_PLUGINS"}
    environment.update(env)
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=300, env=environment)
    assert done.returncode == 0, f"exit {done.returncode}\n{done.stdout}\n{done.stderr}"
    return json.loads(done.stdout.strip().splitlines()[-1])


@needs_core
def test_study_from_file_and_run_with_plugins(tmp_path):
    out = python(f"""
        import json, hmco
        s = hmco.Study.from_file({REACH_TOML!r}, set={SMALL!r}, plugins=[{REACH!r}])
        ds = hmco.run(s, out={str(tmp_path / "reach.h5")!r})
        print(json.dumps({{"runs": s.runs, "plan_runs": s.plan().runs, "params": list(s.param_names),
                           "kind": hmco.scenario_kind(ds), "statuses": sorted(set(ds["status_label"].values.tolist())),
                           "expression": s._expression()}}))
    """)
    assert out["runs"] == out["plan_runs"] == 12
    assert out["params"] == ["machine.stiffness", "machine.damping"]
    assert out["kind"] == "reach" and "diverged" not in out["statuses"]
    assert f"plugins=[{REACH!r}]" in out["expression"], "the resume hint repeats the plugins"


@needs_core
def test_run_of_a_dict_and_keys_with_plugins():
    out = python(f"""
        import json, hmco
        keys = [k["key"] for k in hmco.keys(plugins=[{BANDIT!r}])]
        ds = hmco.run({{"scenario": {{"kind": "bandit", "optimum": 1.0}}, "study": {{"replicates": 3}},
                       "agents": [{{"name": "machine", "sigma": 0.25}}],
                       "learning": {{"update": "sga", "alpha_schedule": "constant", "alpha0": 0.25, "max_updates": 30}}}},
                      plugins=[{BANDIT!r}])
        print(json.dumps({{"keys": keys, "theta": ds["theta_final"].values.ravel().tolist()}}))
    """)
    assert "scenario.optimum" in out["keys"] and "agents.<name>.init.action" in out["keys"]
    assert all(abs(t - 1.0) < 0.3 for t in out["theta"]), out["theta"]
    plain = python("""
        import json, hmco
        print(json.dumps([k["key"] for k in hmco.keys()]))
    """)
    assert "scenario.optimum" not in plain


@needs_core
def test_the_environment_variable_loads_them():
    out = python(f"""
        import json, hmco
        s = hmco.Study.from_file({BANDIT_TOML!r})
        print(json.dumps({{"runs": s.runs}}))
    """, HMCO_PLUGINS=f"{REACH}:{BANDIT}")
    assert out["runs"] == 8


@needs_core
def test_refusals_are_usage_errors_naming_the_path():
    other = os.path.join(PLUGINS, "bad", "libhmco_bad_other_version.so")
    out = python(f"""
        import json, hmco
        caught = {{}}
        for name, paths in (("missing", ["/no/such/plugin.so"]), ("other", [{other!r}])):
            try:
                hmco.Study.from_file({BANDIT_TOML!r}, plugins=paths)
            except hmco.UsageError as e:
                caught[name] = str(e)
        try:
            hmco.Study.from_file({BANDIT_TOML!r}, plugins={BANDIT!r})
        except TypeError as e:
            caught["one path"] = str(e)
        # Refused ones leave the process usable: the bandit still loads, once, before the first study.
        s = hmco.Study.from_file({BANDIT_TOML!r}, plugins=[{BANDIT!r}, {BANDIT!r}])
        caught["runs"] = s.runs
        print(json.dumps(caught))
    """)
    assert out["missing"] == "plugin /no/such/plugin.so: no such plugin file"
    assert out["other"].startswith(f"plugin {other}: it was built for hmco 0.0.1, this is hmco ")
    assert "a list of paths" in out["one path"]
    assert out["runs"] == 8


@needs_core
def test_a_plugin_after_the_first_study_is_refused_one_loaded_before_is_not():
    out = python(f"""
        import json, hmco
        hmco.Study.from_file({BANDIT_TOML!r}, plugins=[{BANDIT!r}])
        again = hmco.Study.from_file({BANDIT_TOML!r}, plugins=[{BANDIT!r}]).runs   # loaded already: fine
        try:
            hmco.Study.from_file({REACH_TOML!r}, plugins=[{REACH!r}])
            late = ""
        except hmco.UsageError as e:
            late = str(e)
        print(json.dumps({{"again": again, "late": late}}))
    """)
    assert out["again"] == 8
    assert out["late"].startswith(f"plugin {REACH}: cannot register its scenario: the scenario registry has already")
    assert "plugins= on the first hmco.Study or hmco.run" in out["late"]


@pytest.fixture(scope="module")
def reach_file(tmp_path_factory):
    """The reach study (3 cells × 4 replicates) run by `hmco --plugin`; read below without it."""
    out = tmp_path_factory.mktemp("reach") / "reach.h5"
    args = [a for k, v in SMALL.items() for a in ("--set", f"{k}={v}")]
    subprocess.run([EXE, "--plugin", REACH, "run", REACH_TOML, "-o", str(out), "-q", *args], check=True,
                   capture_output=True, timeout=300)
    return out


@needs_exe
def test_load_summary_and_figures_without_the_plugin(reach_file, tmp_path, monkeypatch):
    import hmco
    from hmco import figures

    monkeypatch.setenv("HMCO_PYTHON_CHECKS", "1")  # the Python checks: no native module at all
    ds = hmco.load(reach_file)
    assert "hmco._core" not in sys.modules, "reading needs no native module and no plugin"
    assert hmco.scenario_kind(ds) == "reach" and hmco.n_cells(ds) == 3
    s = hmco.summary(ds)
    assert (s["optimum"] == "none").all() and (s["return_final_n"] == 4).all() and (s["steps_median"] > 0).all()
    assert not {"zeta_final_median", "kd_star", "beta_deg"} & set(s.variables), "a plugin got a built-in's statistics"
    assert s["param_name"].values.tolist() == ["machine.stiffness", "machine.damping"]
    drawn = figures.figures_for(ds, str(tmp_path / "fig"))
    assert [f["name"] for f in drawn] == ["reward", "params", "gradient"]
    swept = figures.figures_for(ds, str(tmp_path / "sweep"), max_cells=1)
    assert {f["name"] for f in swept} == {"sweep_final_machine.stiffness", "sweep_final_machine.damping",
                                          "sweep_return_final"}
    assert all(os.path.isfile(f["png"]) for f in drawn + swept)


@needs_exe
def test_a_plugins_declared_outputs_load_and_summarize_without_the_plugin(tmp_path, monkeypatch):
    """The bandit declares mean_action (per update) and optimum_final (per run) in its registration
    (tests/scenarios/gaussian_bandit.cpp): hmco.load and hmco summarize read them from the file alone."""
    import numpy as np

    import hmco

    out = tmp_path / "bandit.h5"
    subprocess.run([EXE, "--plugin", BANDIT, "run", BANDIT_TOML, "-o", str(out), "-q"], check=True,
                   capture_output=True, timeout=300)
    monkeypatch.setenv("HMCO_PYTHON_CHECKS", "1")  # the Python checks: no native module at all
    ds = hmco.load(out)
    assert "hmco._core" not in sys.modules, "reading needs no native module and no plugin"
    assert ds.attrs["scenario_outputs"].split() == ["mean_action", "optimum_final"]
    assert ds["mean_action"].dims == ("run", "update") and ds["optimum_final"].dims == ("run",)
    assert ds["mean_action"].attrs["units"] == "m" and ds["mean_action"].attrs["hmco_role"] == "scenario output"
    assert ds["optimum_final"].attrs["long_name"] == "the optimum c at the end of the run"
    assert (ds["optimum_final"].values == 1.5).all()
    assert np.isnan(ds["mean_action"].values[:, 0]).all() and np.isfinite(ds["mean_action"].values[:, 1]).all()
    done = subprocess.run([EXE, "summarize", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "8/8 runs finished" in done.stdout


@needs_exe
def test_the_native_checks_read_a_plugins_file_without_the_plugin(reach_file):
    # With hmco._core (the C++ checks inside hmco.load's reader process) the plugin is not loaded either.
    import hmco
    from hmco.study import _core

    try:
        core = _core()
    except ImportError:
        pytest.skip("hmco._core is not built")
    ds = hmco.load(reach_file)
    assert hmco.scenario_kind(ds) == "reach" and not core.loaded_plugins()
