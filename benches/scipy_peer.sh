#!/bin/sh
# Runs benches/scipy_peer.py in its own venv (created on first use) with numpy and scipy.
# Needs python3 >= 3.11 (tomllib) with the venv module. Arguments are passed through, e.g.
#   benches/scipy_peer.sh --reference "$CARGO_TARGET_DIR/hbm_reference.json" > scipy.json
# VENV overrides the venv location (default: benches/.venv-scipy-peer next to this file),
# PEER the script run in it (default scipy_peer.py; scipy_contact_peer.sh sets it).
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PYTHON:-python3}
VENV=${VENV:-"$HERE/.venv-scipy-peer"}
"$PY" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "scipy_peer needs Python >= 3.11 (tomllib)")'
if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
fi
if ! "$VENV/bin/python" -c 'import numpy, scipy' 2>/dev/null; then
    "$VENV/bin/python" -m pip install --quiet numpy scipy
fi
exec "$VENV/bin/python" "$HERE/${PEER:-scipy_peer.py}" "$@"
