"""The README's Python example, run as written, and its install line: the
extras it names exist in pyproject.toml and bring what the example needs.
`run_tests.sh` runs this file right after installing the package by the
README's line (before the other extras' dependencies are installed)."""

import pathlib
import re
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]


def readme_blocks(lang):
    """The fenced blocks of `lang` in the README's Python section."""
    text = (REPO / "README.md").read_text()
    start = text.index("**Python**")
    section = text[start : text.index("**C and C++**", start)]
    return re.findall(r"```" + lang + r"\n(.*?)```", section, re.S)


def install_extras():
    """The extras of the README's `pip install "./python[...]"` line."""
    (sh,) = readme_blocks("sh")
    line = next(l for l in sh.splitlines() if l.startswith("pip install"))
    m = re.match(r'pip install "?\./python(?:\[([a-z,]+)\])?"?(\s|$)', line)
    assert m, f"the README's install line: {line}"
    return set((m.group(1) or "").split(",")) - {""}


def pyproject_extras():
    """`[project.optional-dependencies]` of python/pyproject.toml: extra ->
    the package names it installs."""
    text = (REPO / "python" / "pyproject.toml").read_text()
    table = text.split("[project.optional-dependencies]")[1].split("\n[")[0]
    out = {}
    for name, deps in re.findall(r"^(\w+)\s*=\s*\[(.*)\]", table, re.M):
        out[name] = {re.match(r'"([A-Za-z0-9_.-]+)', d.strip()).group(1) for d in deps.split(",") if d.strip()}
    return out


def test_the_readme_install_line_brings_what_its_example_uses():
    extras = install_extras()
    known = pyproject_extras()
    assert extras <= known.keys(), f"unknown extras {extras - known.keys()}"
    installed = set().union(*(known[e] for e in extras)) if extras else set()
    (example,) = readme_blocks("python")
    if "to_dataframe" in example:
        assert "pandas" in installed, "the example uses to_dataframe; the install line must bring pandas"


def test_the_readme_python_example_runs_as_written(tmp_path):
    (example,) = readme_blocks("python")
    run = subprocess.run([sys.executable, "-c", example], cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    # Its first print: both collectives, FM eq. 23 and C_Pu, all numbers.
    first = run.stdout.splitlines()[0].split()
    assert len(first) == 4 and all(float(x) == float(x) for x in first), run.stdout
