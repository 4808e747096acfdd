"""README.md's table of config keys is the output of `hmco keys`, pasted: the keys' one description
(engine/fields.hpp and each scenario's registration) is the source, so the table is checked here
against the program, never edited by hand. To refresh it, replace the table inside README.md's
"Every config key" block with what `hmco keys` prints (its lines that start with "|")."""
import os
import subprocess

from python_study_files import EXE, REPO, needs_exe

README = os.path.join(REPO, "README.md")
START = "<details><summary>Every config key"


def _readme_table():
    with open(README, encoding="utf-8") as f:
        text = f.read()
    assert START in text, f"README.md has no block starting {START!r}"
    block = text[text.index(START):]
    block = block[:block.index("</details>")]
    return [line for line in block.splitlines() if line.startswith("|")]


@needs_exe
def test_the_readme_key_table_is_what_hmco_keys_prints():
    printed = subprocess.run([EXE, "keys"], capture_output=True, text=True, check=True).stdout
    table = [line for line in printed.splitlines() if line.startswith("|")]
    readme = _readme_table()
    assert len(table) > 10, printed
    for i, (ours, theirs) in enumerate(zip(readme, table)):
        assert ours == theirs, (f"README.md's key table, row {i}, differs from `hmco keys`:\n"
                                f"  README: {ours}\n  hmco:   {theirs}\n(refresh it as this file's docstring says)")
    assert len(readme) == len(table), (f"README.md's key table has {len(readme)} rows, `hmco keys` prints "
                                       f"{len(table)} (refresh it as this file's docstring says)")
