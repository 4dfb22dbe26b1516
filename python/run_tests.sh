#!/usr/bin/env bash
# Builds the Python package with maturin into a fresh virtual environment
# (pip install from this folder, as the README says) and runs its tests
# against the CLI. Used by .ci/run, which prepares the environment in the
# background first: `--deps-only` makes the environment and installs the
# dependencies and stops; `--no-deps` takes that environment as it is and
# builds and tests the package.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
venv="$repo/target/pyenv"
mode="${1:-}"
case "$mode" in
  ""|--deps-only|--no-deps) ;;
  *) echo "usage: $0 [--deps-only | --no-deps]" >&2; exit 2 ;;
esac
if [ "$mode" != "--no-deps" ]; then
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2" numpy pytest pandas
  # The optional extras' tests: OpenMDAO, and pandas with Dask for the
  # studies.
  "$venv/bin/pip" install --quiet --disable-pip-version-check openmdao pandas "dask[distributed]"
fi
if [ "$mode" = "--deps-only" ]; then
  exit 0
fi
# Share the repository's target folder so the library's dependencies are
# compiled once.
PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$repo/target" "$venv/bin/pip" install --quiet --disable-pip-version-check \
  --no-build-isolation "$here"
COAX_BEMT_CLI="${COAX_BEMT_CLI:-$repo/target/release/coax-bemt}" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests"
