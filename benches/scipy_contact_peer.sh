#!/bin/sh
# Runs benches/scipy_contact_peer.py through scipy_peer.sh (a venv with numpy and scipy,
# created on first use; Python >= 3.11), the venv under target/ unless VENV is set. The
# reference comes from the Rust bench, run first:
#   cargo bench --bench contact_time     # writes $CARGO_TARGET_DIR/contact_reference.json
#   benches/scipy_contact_peer.sh --reference "${CARGO_TARGET_DIR:-target}/contact_reference.json" > peer.json
# Arguments are passed through.
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
VENV=${VENV:-"${CARGO_TARGET_DIR:-$(dirname "$HERE")/target}/venv-scipy-peer"} \
    PEER=scipy_contact_peer.py exec "$HERE/scipy_peer.sh" "$@"
