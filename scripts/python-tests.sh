#!/usr/bin/env bash
# The Python package (python/, docs/PYTHON.md): a virtual environment (created once, under the
# Cargo target folder), maturin, NumPy, pytest, matplotlib and, when it installs, python-control
# from PyPI; then `pip install ./python` (the extension built once, in release, by maturin),
# the pytest suite of python/tests and the quickstart under a headless matplotlib backend.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
target=${CARGO_TARGET_DIR:-$root/target}
venv=$target/py-venv
start=$SECONDS
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
py=$venv/bin/python
# The build backend runs `maturin` from the environment.
export PATH=$venv/bin:$PATH
pip=("$py" -m pip --disable-pip-version-check --quiet)
"${pip[@]}" install maturin numpy pytest matplotlib
# Optional: the interop tests (Design.observer_ss / loop_ss) skip without it.
if ! "${pip[@]}" install control; then
    echo "python-tests: python-control did not install; its tests will be skipped"
fi
echo "python-tests: environment ready after $((SECONDS - start)) s"
# The package's own workspace builds into its own folder beside the root's artifacts.
CARGO_TARGET_DIR=$target/python "${pip[@]}" install --no-build-isolation --force-reinstall --no-deps ./python
echo "python-tests: package built and installed after $((SECONDS - start)) s"
# The CLI the tests agree with: the one `cargo test --workspace` built (.ci/run runs it first),
# else built here (dev profile, like the tests' binaries).
export FTOFC_CLI=${FTOFC_CLI:-$target/debug/ftofc-design}
if [ ! -x "$FTOFC_CLI" ]; then
    cargo build --quiet -p ftofc-design --bin ftofc-design
fi
set +e
# From the root: python/ on sys.path would shadow the installed package with its sources.
"$py" -m pytest -q python/tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "python-tests: error: pytest collected no tests (exit 5)"
    exit 1
elif [ "$rc" -ne 0 ]; then
    exit "$rc"
fi
MPLBACKEND=Agg "$py" python/examples/quickstart.py --out "$target/quickstart.png"
echo "python-tests: done after $((SECONDS - start)) s"
