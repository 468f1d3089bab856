"""The README's Python example runs as written."""

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_python_example_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README must show how to use smsdem from Python"
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    result = scope["result"]
    assert result.cut_distance > 0.0029 and result.mean_force > 0
    assert result.snapshots[-1].pore_pressure is not None
    assert (tmp_path / "runs" / "black-20MPa" / "summary.json").is_file()
