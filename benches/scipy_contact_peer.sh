#!/bin/sh
# Runs benches/scipy_contact_peer.py in a venv under target/ (created on first use) with
# numpy and scipy. Needs python3 >= 3.11 (tomllib) with the venv module. The reference
# comes from the Rust bench (run it first):
#   cargo bench --bench contact_time            # writes $CARGO_TARGET_DIR/contact_reference.json
#   benches/scipy_contact_peer.sh --reference "${CARGO_TARGET_DIR:-target}/contact_reference.json" > peer.json
# Arguments are passed through. VENV overrides the venv location.
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$HERE")
PY=${PYTHON:-python3}
VENV=${VENV:-"${CARGO_TARGET_DIR:-$ROOT/target}/venv-scipy-peer"}
"$PY" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "scipy_contact_peer needs Python >= 3.11 (tomllib)")'
if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
fi
if ! "$VENV/bin/python" -c 'import numpy, scipy' 2>/dev/null; then
    "$VENV/bin/python" -m pip install --quiet numpy scipy
fi
exec "$VENV/bin/python" "$HERE/scipy_contact_peer.py" "$@"
