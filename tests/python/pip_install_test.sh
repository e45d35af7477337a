#!/usr/bin/env bash
# The acceptance test of `pip install .`: PYTHON SOURCE_DIR WORK_DIR. Creates a fresh venv in WORK_DIR,
# installs the package from SOURCE_DIR with its test extras, and runs bindings/python/tests against it
# (the installed module, libvic and `vic` console entry; no VIC_CLI, no PYTHONPATH).
set -euo pipefail
python=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv "$work/venv"
# ccache keys on the compiler's name too: build with the one CMake picks for build/ (scikit-build-core
# would take Python's sysconfig CXX, x86_64-linux-gnu-g++), so the engine's objects come from the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$source} CC=${CC:-cc} CXX=${CXX:-c++}
unset VIC_CLI PYTHONPATH
start=$(date +%s)
"$work/venv/bin/python" -m pip install --disable-pip-version-check -q "$source[test]"
echo "pip install .[test] took $(( $(date +%s) - start )) s" >&2
cd "$work"
"$work/venv/bin/python" -c 'import vic, sys; print("vic", vic.__version__, "from", vic.__file__, file=sys.stderr)'
exec "$work/venv/bin/python" -m pytest -q -p no:cacheprovider --basetemp="$work/tmp" "$source/bindings/python/tests"
