"""hmco.seed_agreement: claim × seed table of the report's verdicts; exit 1 only when two seeds decide
a claim differently, an undecided (or pending) seed next to a decided one is agreement with a caveat.
The "seeds" are results folders of golden files (data/golden) standing in for a study."""
import os
import shutil
import sys
import tomllib

import pytest

pytest.importorskip("h5py")
pytest.importorskip("xarray")

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
from hmco import seed_agreement, toml_write  # noqa: E402
from hmco.rules.base import NOT, PARTLY, PENDING, REPRODUCED, UNDECIDED, Verdict  # noqa: E402

GOLDEN = os.path.join(REPO, "data", "golden")
REFERENCE = os.path.join(REPO, "data", "thesis_reference.toml")


def _results(path, golden):
    """A results folder whose joystick_beta50 study is the golden file `golden`."""
    path.mkdir(parents=True)
    shutil.copy(os.path.join(GOLDEN, golden + ".h5"), path / "joystick_beta50.h5")
    return str(path)


def _reference(tmp_path, share_reproduced):
    """The thesis' claims with the β = 50° claim judged at `share_reproduced` (8 of 8 runs, Wilson CI
    [68%, 100%]: reproduced at 65%, undecided at 90%)."""
    with open(REFERENCE, "rb") as f:
        ref = tomllib.load(f)
    for c in ref["claim"]:
        if c["id"] == "joystick_beta50_converges":
            c["rule"]["share_reproduced"] = share_reproduced
    path = tmp_path / f"reference_{share_reproduced}.toml"
    path.write_text(toml_write.dumps(ref))
    return str(path)


def _run(capsys, tmp_path, dirs, share_reproduced):
    rc = seed_agreement.main([*dirs, "--reference", _reference(tmp_path, share_reproduced), "--beyond", "",
                              "--bench-dir", str(tmp_path)])
    out = capsys.readouterr().out
    rows = {line.split(" | ")[0].lstrip("| "): line for line in out.splitlines() if line.startswith("| ")}
    return rc, rows["joystick_beta50_converges"], out


def test_same_verdicts_agree(tmp_path, capsys):
    dirs = [_results(tmp_path / f"s{i}", "joystick_tiny") for i in range(3)]
    rc, row, out = _run(capsys, tmp_path, dirs, 0.65)
    assert rc == 0 and row.count("| reproduced") == 3 and row.rstrip(" |").endswith("| agree")
    assert "0 disagree" in out


def test_a_decided_verdict_that_flips_disagrees(tmp_path, capsys):
    dirs = [_results(tmp_path / "s1", "joystick_tiny"), _results(tmp_path / "s2", "joystick_tiny"),
            _results(tmp_path / "s3", "joystick_fail")]
    rc, row, out = _run(capsys, tmp_path, dirs, 0.65)
    assert rc == 1
    assert "DISAGREE: not reproduced vs reproduced" in row and "1 disagree" in out


def test_undecided_next_to_decided_is_agreement_with_a_caveat(tmp_path, capsys):
    # At 90% the good file is undecided (its CI [68, 100] straddles 90% but not 50%: partly or
    # reproduced); the failing one is decided not reproduced.
    dirs = [_results(tmp_path / "s1", "joystick_tiny"), _results(tmp_path / "s2", "joystick_fail")]
    rc, row, _ = _run(capsys, tmp_path, dirs, 0.9)
    assert rc == 0
    assert "undecided (partly … reproduced)" in row
    assert f"agree, with caveat: undecided in {os.path.normpath(dirs[0])}, not reproduced elsewhere" in row


def test_agreement_words():
    labels = ["a", "b", "c"]
    assert seed_agreement.agreement([REPRODUCED] * 3, labels)[0] == "agree"
    assert seed_agreement.agreement([Verdict(PARTLY, REPRODUCED), REPRODUCED, PENDING], labels) == (
        "agree, with caveat", "agree, with caveat: undecided or pending in a, c, reproduced elsewhere")
    assert seed_agreement.agreement([PARTLY, NOT, UNDECIDED], labels)[0] == "DISAGREE"
    assert seed_agreement.agreement([UNDECIDED, PENDING, UNDECIDED], labels)[1].endswith("decided nowhere")


def test_bad_usage_exits_2(tmp_path, capsys):
    one = _results(tmp_path / "s1", "joystick_tiny")
    assert seed_agreement.main([one]) == 2
    assert seed_agreement.main([one, str(tmp_path / "missing")]) == 2
    assert "missing: not a folder" in capsys.readouterr().err
    assert seed_agreement.main([one, one, "--reference", str(tmp_path / "none.toml")]) == 2
