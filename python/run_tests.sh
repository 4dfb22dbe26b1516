#!/usr/bin/env bash
# Builds the Python package with maturin into fresh virtual environments
# (pip install from this folder, as the README says) and runs its tests
# against the CLI. Used by .ci/run, which prepares the environments in the
# background first: `--deps-only` makes them and installs the dependencies
# and stops; `--no-deps` takes them as they are and builds and tests the
# package. With no argument, both in turn.
#
# Two environments: `pyenv-readme` has only the build tool and the test
# runner, so that the README's own install line (`pip install
# "./python[pandas]"`) must bring what its example uses
# (tests/test_readme.py); `pyenv` has every optional extra for the rest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
venv="$repo/target/pyenv"
readme_venv="$repo/target/pyenv-readme"
mode="${1:-}"
case "$mode" in
  ""|--deps-only|--no-deps) ;;
  *) echo "usage: $0 [--deps-only | --no-deps]" >&2; exit 2 ;;
esac
pip_quiet=(--quiet --disable-pip-version-check)
if [ "$mode" != "--no-deps" ]; then
  rm -rf "$venv" "$readme_venv"
  python3 -m venv "$readme_venv"
  "$readme_venv/bin/pip" install "${pip_quiet[@]}" "maturin>=1.5,<2" pytest
  python3 -m venv "$venv"
  "$venv/bin/pip" install "${pip_quiet[@]}" "maturin>=1.5,<2" numpy pytest pandas
  # The optional extras' tests: OpenMDAO, and pandas with Dask for the
  # studies.
  "$venv/bin/pip" install "${pip_quiet[@]}" openmdao pandas "dask[distributed]"
fi
if [ "$mode" = "--deps-only" ]; then
  exit 0
fi
# Share the repository's target folder so the library's dependencies are
# compiled once (the second install reuses the first's build).
PATH="$readme_venv/bin:$PATH" CARGO_TARGET_DIR="$repo/target" "$readme_venv/bin/pip" install "${pip_quiet[@]}" \
  --no-build-isolation "$here[pandas]"
"$readme_venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests/test_readme.py"
PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$repo/target" "$venv/bin/pip" install "${pip_quiet[@]}" \
  --no-build-isolation "$here"
COAX_BEMT_CLI="${COAX_BEMT_CLI:-$repo/target/release/coax-bemt}" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests"
