"""The README's Python example runs as written."""

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_python_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README must show how to use smsdem from Python"
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    sim, tool = scope["sim"], scope["tool"]
    assert sim.time >= 2e-4 and len(tool.history) > 0
    assert sim.pore_pressure is not None and sim.energy["boundary_work"] > 0
