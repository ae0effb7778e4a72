#!/bin/sh
# Regenerates every figure in docs/figures/ (SVG, PNG and CSV) at the default settings.
# Run from the repository root: sh docs/figures/regenerate.sh (builds the release binary).
# tests/figures_current.rs checks that the committed CSVs are what this produces.
set -e
cargo build --release --quiet
g=${CARGO_TARGET_DIR:-target}/release/gearhbm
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
# the backlash figures of nasa-like-backlash (its [contact] asks for the backlash model):
# Fig. 4 with the backlash branch and the run-up/run-down figure, into docs/figures/backlash;
# the other figures of that run are nasa-like's linear ones (few 6DOF speeds: not kept)
tmp=$(mktemp -d)
$g figures examples/cases/nasa-like-backlash.toml --out $tmp --png --quiet --sixdof-steps 2 >/dev/null
mkdir -p $out/backlash
for s in fig4_mesh_orders fig_run_up_down; do
  cp $tmp/$s.svg $tmp/$s.png $tmp/$s.csv $out/backlash/
done
rm -rf $tmp
