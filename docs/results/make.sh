#!/usr/bin/env bash
# Re-make the checked-in results of the paper's experiment (Section 5): every table in this
# folder comes from the sweeps below. Run from the repository root after installing tampkit.
# Each sweep writes its jobs under /tmp; only the tables are kept here.
set -euo pipefail
out=$(cd "$(dirname "$0")" && pwd)
work=${TMPDIR:-/tmp}/tampkit-results
rm -rf "$work"
quiet=(output.pictures=false output.animation=false)

sweep() {  # name, then tampkit overrides
  local name=$1
  shift
  .venv/bin/tampkit -m "$@" "${quiet[@]}" "hydra.sweep.dir=$work/$name"
  mkdir -p "$out/$name"
  for table in summary table3 table4; do
    if [ -f "$work/$name/$table.md" ]; then
      cp "$work/$name/$table.md" "$work/$name/$table.csv" "$out/$name/"
    fi
  done
}

# Table 3 and Table 4: the 24 scenarios, for each robot.
sweep kuka +robot=kuka +scene=tray_a,tray_b,tray_c,tray_d,tray_e,tray_f scene.cups=1,2,3,4
sweep justin +robot=justin +scene=tray_a,tray_b,tray_c,tray_d,tray_e,tray_f scene.cups=1,2,3,4 budget.seconds=60
# Tray F with four cups varies between runs in the paper: several seeds.
sweep tray_f_seeds +robot=kuka +scene=tray_f scene.cups=4 seed=0,1,2,3,4,5,6,7,8,9
# How success and time depend on the backtracking limits (tray D, four cups).
sweep backtracking +robot=kuka +scene=tray_d scene.cups=4 backtrack.geometric=0,1,3,6 backtrack.symbolic=0,1,4
