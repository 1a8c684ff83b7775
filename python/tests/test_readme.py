"""The README's Python example runs as written (from the source tree, as a new user would)."""
import os
import re

from conftest import SOURCE


def test_readme_example(tmp_path, monkeypatch, capsys):
    text = (SOURCE / "README.md").read_text()
    section = text[text.index("## Python\n"):]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(SOURCE)
    ns = {}
    exec(compile(block.replace('r.write("run.csv")', 'r.write(%r)' % str(tmp_path / "run.csv")), "README.md", "exec"), ns)
    assert (tmp_path / "run.csv").exists() and (tmp_path / "run.provenance.json").exists()
    assert ns["c"].passed and len(ns["s"]) == 25 and ns["s"].failed == 0
    assert "compare copper_uniaxial_strain_1e3" in capsys.readouterr().out
