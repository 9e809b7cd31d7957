"""The README's Python example runs as written (from the repository root)."""

import re

from conftest import ROOT


def test_readme_python_example(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text()
    section = text[text.index("\n## Python\n") :]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks, "README's Python section has no python block"
    code = blocks[0]
    assert 10 <= len(code.strip().splitlines()) <= 20
    monkeypatch.chdir(ROOT)
    ns = {}
    exec(compile(code, "README.md", "exec"), ns)
    out = capsys.readouterr().out
    assert out.startswith("(") and "7)" in out.splitlines()[0]
    assert ns["plan"].path.shape[1] == 7
    assert ns["free"].shape == (100_000,) and ns["free"].dtype == bool
    assert 0 < ns["free"].sum() < 100_000
