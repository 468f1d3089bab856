"""The README's examples run as written, and the citation file names what is installed."""

import re
from pathlib import Path

import smsdem as sd
from smsdem.case import Case
from smsdem.sweep_rows import row
from smsdem.sweeps import TABLE, SweepResult

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"


def test_readme_python_example_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README must show how to use smsdem from Python"
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    result = scope["result"]
    # Far enough for the means to be of several chips' cycles (more than one cutting depth engaged).
    assert result.cut_distance > 0.0119 and result.mean_force > 0 and len(result.peaks) > 1
    assert result.snapshots[-1].pore_pressure is not None
    assert (tmp_path / "runs" / "black-20MPa" / "summary.json").is_file()


def _block(needle: str) -> str:
    return next(b for b in re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S) if needle in b)


def test_readme_sweep_example_sweeps_only_in_the_process_run_as_a_script(tmp_path, monkeypatch):
    # The local pool spawns its workers, and each runs the script again as __mp_main__: a sweep
    # started there too breaks the pool, and every case fails.
    import smsdem as sd

    calls = []
    monkeypatch.setattr(sd, "sweep", lambda cases, out, **kw: calls.append(cases) or SweepResult([], Path(out) / TABLE))
    monkeypatch.chdir(tmp_path)
    code = compile(_block("sd.sweep("), "README.md", "exec")
    exec(code, {"__name__": "__mp_main__"})
    assert calls == []
    exec(code, {"__name__": "__main__"})
    assert len(calls) == 1 and len(calls[0]) == 8


def test_readme_sweep_example_names_columns_the_table_has(tmp_path):
    columns = re.search(r"dataframe\(\)\[\[(.*?)\]\]", _block("sd.sweep(")).group(1)
    case = Case(scale=0.05, distance=0.0005, threads=1, backend="cpu")
    table_row = row("a", case, "done", 1, None, case.run(tmp_path, progress=False).summary())
    assert {c.strip(' "') for c in columns.split(",")} <= set(table_row)


def test_readme_lab_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(_block("lab.uniaxial_compression("), "README.md", "exec"), scope)
    # BLACK's calibrated values, Table 2's 33.73 MPa, 9.85 GPa and 3.84 MPa, within one packing's scatter.
    assert 20e6 < scope["ucs"].ucs_pa < 45e6 and 1.5e6 < scope["disk"].tensile_strength_pa < 8e6
    assert (tmp_path / "runs" / "ucs-py" / "summary.json").is_file()


def test_the_citation_file_names_the_version_installed():
    text = (ROOT / "CITATION.cff").read_text()
    assert re.search(r'^version: "([^"]+)"$', text, re.M).group(1) == sd.__version__
    assert re.search(r"^cff-version: 1\.2\.0$", text, re.M)
