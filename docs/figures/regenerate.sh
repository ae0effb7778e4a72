#!/bin/sh
# Regenerates every figure in docs/figures/ (SVG, PNG and CSV) at the default settings.
# Run from the repository root: sh docs/figures/regenerate.sh (builds the release binary).
# tests/figures_current.rs checks that the committed CSVs are what this produces.
set -e
cargo build --release --quiet
g=target/release/gearhbm
out=docs/figures
$g figures examples/cases/nasa-like.toml --out $out --png --quiet \
  --fig11 examples/cases/fig11-involute.toml examples/cases/fig11-long-relief.toml
$g sweep examples/cases/nasa-like.toml --from 500 --to 20000 --steps 160 \
  --plot $out/sweep_nasa_like.svg --quiet 2>/dev/null
$g sweep examples/cases/nasa-like.toml --from 500 --to 20000 --steps 160 \
  --plot $out/sweep_nasa_like.png --quiet 2>/dev/null
$g stability-map examples/cases/nasa-like.toml --from 3000 --to 40000 --steps 150 \
  --param damping_ratio --values 0:0.1:41 --plot $out/stability_nasa_like.svg
$g stability-map examples/cases/nasa-like.toml --from 3000 --to 40000 --steps 150 \
  --param damping_ratio --values 0:0.1:41 --plot $out/stability_nasa_like.png
