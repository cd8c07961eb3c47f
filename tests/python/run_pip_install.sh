#!/usr/bin/env bash
# `pip install .` as a Python user does it: a fresh virtual environment of
# Debian's Python (its NumPy and pytest visible), pip building the module
# through scikit-build-core (pyproject.toml; the pinned backend comes from
# PyPI), then the pytest suite against the installed module, not the build's.
# Usage: run_pip_install.sh SOURCE_DIR OUT_DIR MODEL_DIR TEST_DATA_DIR
set -euo pipefail
src=$1 out=$2 models=$3 data=$4
rm -rf "$out/venv" && mkdir -p "$out"
/usr/bin/python3 -m venv --system-site-packages "$out/venv"
# The CMake build directory is kept between runs: only the first one compiles everything.
CMAKE_BUILD_PARALLEL_LEVEL=2 "$out/venv/bin/pip" install --disable-pip-version-check -q \
  --config-settings=build-dir="$out/cmake-build" "$src"
cd "$out"
where=$(env -u PYTHONPATH "$out/venv/bin/python" -c 'import hrik; print(hrik.__file__)')
[[ "$where" == "$out/venv/"* ]] || { echo "FAIL: hrik imported from $where, not the environment pip installed into"; exit 1; }
echo "pip installed hrik into $where"
env -u PYTHONPATH HRIK_MODEL_DIR="$models" HRIK_TEST_DATA="$data" \
  "$out/venv/bin/python" -m pytest -q -p no:cacheprovider "$src/tests/python"
