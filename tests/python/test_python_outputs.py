"""hmco.run(out=...) writes only its own output (analysis/results/output_claim.hpp, as `hmco run -o`):
never the study file under any spelling, never another output's working file (live or not), never
an empty path; its numbers are range-checked as hmco.UsageError naming the argument."""
import os
import subprocess
import time

import pytest

import hmco
from python_study_files import EXE, SMALL, needs_core, needs_exe, small_study_file

pytestmark = needs_core


def spellings(tmp_path, study):
    """The study file by other names: relative, with . and .., a symlink, a hard link, a pathlib.Path."""
    (tmp_path / "sub").mkdir()
    os.symlink(study, tmp_path / "link.toml")
    os.link(study, tmp_path / "hard.toml")
    return [study, os.path.join(tmp_path, ".", "small.toml"), os.path.join(tmp_path, "sub", "..", "small.toml"),
            tmp_path / "link.toml", tmp_path / "hard.toml", tmp_path / "small.toml"]


def test_the_study_file_is_never_the_output(tmp_path):
    study = small_study_file(tmp_path)
    text = open(study).read()
    for out in spellings(tmp_path, study):
        for source in (study, hmco.Study.from_file(study), hmco.Study.from_file(tmp_path / "link.toml")):
            with pytest.raises(hmco.UsageError, match="is the study file itself"):
                hmco.run(source, out=out, overwrite=True)
    assert open(study).read() == text
    assert os.path.islink(tmp_path / "link.toml")
    assert sorted(os.listdir(tmp_path)) == ["hard.toml", "link.toml", "small.toml", "sub"]


def test_a_working_file_name_is_never_the_output(tmp_path):
    for suffix in (".partial", ".building", ".lock"):
        target = tmp_path / f"x.h5{suffix}"
        for exists in (False, True):
            if exists:
                target.write_text("precious")
            with pytest.raises(hmco.UsageError, match=rf"x\.h5{suffix} has the name of .* of the output .*x\.h5"):
                hmco.run(SMALL, out=target, overwrite=True)
            if exists:
                assert target.read_text() == "precious"
        target.unlink()
    assert os.listdir(tmp_path) == []


def test_an_empty_out_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # where a default name (small.h5) would appear
    with pytest.raises(hmco.UsageError, match=r'^out="": the output path is empty$'):
        hmco.run(SMALL, out="")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("name, value, message", [
    ("threads", 2**40, r"^threads 1099511627776 is out of range: allowed \[0, 1024\]$"),
    ("threads", -1, r"^threads -1 is out of range: allowed \[0, 1024\]$"),
    ("lanes", 2**64, r"^lanes 18446744073709551616 is out of range: allowed \[0, 1048576\]$"),
    ("checkpoint_runs", 2**70, r"^checkpoint_runs 1180591620717411303424 is out of range: allowed \[1, 1e12\]$"),
    ("checkpoint_runs", 0, r"^checkpoint_runs 0 is out of range: allowed \[1, 1e12\]$"),
    ("checkpoint_seconds", 1e300, r"^checkpoint_seconds 1e\+300 is out of range: allowed \(0, 1e6\]$"),
    ("checkpoint_seconds", 2**2000, r"^checkpoint_seconds \d+.* is out of range: allowed \(0, 1e6\]$"),
    ("checkpoint_seconds", float("nan"), r"^checkpoint_seconds nan is not a finite number"),
])
def test_numbers_out_of_range_are_usage_errors(tmp_path, name, value, message):
    with pytest.raises(hmco.UsageError, match=message):
        hmco.run(SMALL, out=tmp_path / "a.h5", **{name: value})
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("name, value", [("threads", "2"), ("threads", 2.0), ("lanes", True), ("checkpoint_runs", None),
                                         ("checkpoint_seconds", "5"), ("overwrite", "no"), ("resume", 1)])
def test_numbers_and_flags_of_another_type_are_type_errors(tmp_path, name, value):
    with pytest.raises(TypeError, match=rf"^{name} must be"):
        hmco.run(SMALL, out=tmp_path / "a.h5", **{name: value})
    assert os.listdir(tmp_path) == []


def test_numpy_numbers_are_numbers(tmp_path):
    np = pytest.importorskip("numpy")
    ds = hmco.run(SMALL, out=tmp_path / "a.h5", threads=np.int64(1), lanes=np.int32(3),
                  checkpoint_seconds=np.float64(1.0), checkpoint_runs=np.int64(2), set={"study.replicates": 1})
    assert ds.sizes["run"] == 2


@needs_exe
def test_the_live_files_of_a_running_cli_study_are_untouchable(tmp_path):
    """While `hmco run -o o.h5` runs, hmco.run onto its journal, lock, unfinished file or result
    (overwrite=True) is refused naming that process, which then finishes and leaves only o.h5."""
    study = small_study_file(tmp_path, replicates=3000)
    out = tmp_path / "o" / "o.h5"
    out.parent.mkdir()
    cli = subprocess.Popen([EXE, "run", study, "-q", "--threads", "1", "--lanes", "1", "-o", out],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        journal = tmp_path / "o" / "o.h5.partial"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and (not journal.exists() or journal.stat().st_size < 5000):
            time.sleep(0.02)
        assert cli.poll() is None, "the study ended before it could be contended"
        for suffix in (".partial", ".lock", ".building", ""):
            with pytest.raises(hmco.UsageError, match=rf"in use by process {cli.pid} "):
                hmco.run(SMALL, out=f"{out}{suffix}", overwrite=True)
        assert cli.poll() is None, "the study ended while it was contended: the test proves nothing"
        cli.terminate()  # SIGTERM: it stops as on Ctrl-C, its journal kept
        _, err = cli.communicate(timeout=120)
    finally:
        if cli.poll() is None:
            cli.kill()
            cli.wait()
    assert cli.returncode == 130, err
    assert "finished runs saved in" in err
    assert sorted(os.listdir(out.parent)) == ["o.h5.partial"]
