#!/usr/bin/env bash
# Builds the Python package with maturin into a fresh virtual environment
# (pip install from this folder, as the README says) and runs its tests
# against the CLI. Used by .ci/run.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
venv="$repo/target/pyenv"
rm -rf "$venv"
python3 -m venv "$venv"
# The build tool and the test runner only: the package's own dependencies
# come from the README's install line (`pip install "./python[pandas]"`),
# after which its example runs (tests/test_readme.py).
"$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2" pytest
# Share the repository's target folder so the library's dependencies are
# compiled once.
PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$repo/target" "$venv/bin/pip" install --quiet --disable-pip-version-check \
  --no-build-isolation "$here[pandas]"
"$venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests/test_readme.py"
# The optional extras' tests: OpenMDAO, and pandas with Dask for the
# studies.
"$venv/bin/pip" install --quiet --disable-pip-version-check openmdao pandas "dask[distributed]"
COAX_BEMT_CLI="${COAX_BEMT_CLI:-$repo/target/release/coax-bemt}" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests"
