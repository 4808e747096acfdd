"""hmco.run: the file of `hmco run`, its data-safety rules, the progress bar, Ctrl-C and resume."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import hmco
from python_study_files import REPO, SMALL, hmco_cli, needs_core, needs_exe, same_datasets, small_study_file

pytestmark = needs_core


@needs_exe
def test_file_equals_hmco_run(tmp_path):
    study = small_study_file(tmp_path)
    cli = hmco_cli("run", study, "-q", "--threads", "1", "-o", tmp_path / "cli.h5")
    assert cli.returncode == 0, cli.stderr
    ds = hmco.run(hmco.Study.from_file(study), out=tmp_path / "py.h5", threads=2, lanes=5)
    same, diff = same_datasets(tmp_path / "cli.h5", tmp_path / "py.h5")
    assert same, diff
    assert ds.sizes["run"] == 12 and ds.attrs["path"] == str(tmp_path / "py.h5")
    assert not os.path.exists(tmp_path / "py.h5.partial") and not os.path.exists(tmp_path / "py.h5.lock")
    # The same study as a dict, and --set / --seed as set= / seed=.
    hmco.run(SMALL, out=tmp_path / "dict.h5", progress=False)
    same, diff = same_datasets(tmp_path / "cli.h5", tmp_path / "dict.h5")
    assert same, diff
    cli = hmco_cli("run", study, "-q", "--seed", "9", "--set", "learning.gamma=0.5", "-o", tmp_path / "cli9.h5")
    assert cli.returncode == 0, cli.stderr
    hmco.run(study, out=tmp_path / "py9.h5", seed=9, set={"learning.gamma": 0.5})
    same, diff = same_datasets(tmp_path / "cli9.h5", tmp_path / "py9.h5")
    assert same, diff


def test_out_none_is_a_temporary_file():
    ds = hmco.run(SMALL, set={"study.replicates": 2})
    assert ds.sizes["run"] == 4 and np.all(ds["status"].values >= 0)
    assert not os.path.exists(os.path.dirname(ds.attrs["path"]))  # loaded into memory, then deleted


def test_refusals_are_the_clis(tmp_path):
    out = tmp_path / "a.h5"
    hmco.run(SMALL, out=out, set={"study.replicates": 1})
    with pytest.raises(hmco.UsageError, match=r"a\.h5 exists; pass --overwrite to replace it$"):
        hmco.run(SMALL, out=out, set={"study.replicates": 1})
    hmco.run(SMALL, out=out, set={"study.replicates": 2}, overwrite=True)
    assert hmco.load(out).sizes["run"] == 4
    with pytest.raises(hmco.UsageError, match=r"^--resume: no journal .*b\.h5\.partial to resume"):
        hmco.run(SMALL, out=tmp_path / "b.h5", resume=True)
    with pytest.raises(hmco.UsageError, match=r"^threads 2000 is out of range: allowed \[0, 1024\]$"):
        hmco.run(SMALL, out=tmp_path / "c.h5", threads=2000)
    with pytest.raises(hmco.UsageError, match="needs out="):
        hmco.run(SMALL, resume=True)
    # The output's lock is the CLI's: a held lock refuses the run, naming its owner.
    lock = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import fcntl, os, time
        fd = os.open({str(tmp_path / 'd.h5.lock')!r}, os.O_RDWR | os.O_CREAT)
        fcntl.flock(fd, fcntl.LOCK_EX)
        os.write(fd, b"pid 1\\ncommand the-other-run\\n")
        print('locked', flush=True)
        time.sleep(60)""")], stdout=subprocess.PIPE, text=True)
    try:
        assert lock.stdout.readline().strip() == "locked"
        with pytest.raises(hmco.UsageError, match=r"d\.h5 is in use by .*the-other-run"):
            hmco.run(SMALL, out=tmp_path / "d.h5")
    finally:
        lock.kill()
        lock.wait()
    assert not (tmp_path / "d.h5").exists()


def test_progress_bar(tmp_path, capsys):
    pytest.importorskip("tqdm")
    hmco.run(SMALL, out=tmp_path / "a.h5", progress=True)
    err = capsys.readouterr().err
    assert "12/12" in err and "wrote" in err
    hmco.run(SMALL, out=tmp_path / "b.h5")  # progress=None: stderr is no terminal here
    assert capsys.readouterr().err == ""


# A study long enough to be interrupted: ~1 s of work per thousand runs on the development machine.
LONG = textwrap.dedent("""
    import sys
    sys.path.insert(0, {package!r})
    import hmco
    study = hmco.Study({config!r}, set={{"study.replicates": {replicates}}})
    try:
        hmco.run(study, out={out!r}, threads=1, lanes=8, checkpoint_runs=1)
    except KeyboardInterrupt as e:
        print("KeyboardInterrupt", *getattr(e, "__notes__", []), sep="\\n")
        sys.exit(3)
    print("finished")
""")


@needs_exe
def test_ctrl_c_keeps_the_journal_and_resume_finishes_it(tmp_path):
    out = tmp_path / "long.h5"
    replicates = 4000
    script = LONG.format(package=os.path.join(REPO, "analysis", "python"), config=SMALL, replicates=replicates,
                         out=str(out))
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
    journal = tmp_path / "long.h5.partial"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (not journal.exists() or journal.stat().st_size < 20000):
        time.sleep(0.05)  # until some runs are in the journal
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert child.returncode == 3, (stdout, stderr)
    assert stdout.startswith("KeyboardInterrupt\ninterrupted after "), stdout
    assert "resume=True)" in stdout
    assert journal.exists() and not out.exists()
    # Resume in this process; the file equals an uninterrupted run of the CLI.
    study = hmco.Study(SMALL, set={"study.replicates": replicates})
    ds = hmco.run(study, out=out, resume=True, threads=2)
    assert ds.sizes["run"] == 2 * replicates and not journal.exists()
    study_file = small_study_file(tmp_path, replicates)
    cli = hmco_cli("run", study_file, "-q", "-o", tmp_path / "whole.h5")
    assert cli.returncode == 0, cli.stderr
    same, diff = same_datasets(tmp_path / "whole.h5", out)
    assert same, diff
