#!/usr/bin/env bash
# Campaign throughput on the local Slurm cluster (slurm-local.sh) with 1, 2 and 4 slurmd
# workers of one CPU each: a small calibration (loam, 4 conditions, SEEDS seeds, one
# evaluation each, the slurm test's cheap runs) through --executor slurm; prints runs per
# hour and the scheduler's overhead per task (submit -> start, end -> merge) from the
# executor's summary line. Not a test: numbers depend on the machine.
#   tools/scripts/bench-campaign.sh [build/tools/rig/rig] [SEEDS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
rig=${1:-$here/../../build/tools/rig/rig}
seeds=${2:-4}
tmp=$(mktemp -d /tmp/rig-bench-campaign.XXXXXX)
trap '"$here/slurm-local.sh" stop >/dev/null; rm -rf "$tmp"' EXIT
printf "%-8s %-6s %-8s %-10s %-12s %-14s %-14s\n" workers tasks wall_s runs_per_h run_s submit_start_s end_merge_s
for n in ${RIG_BENCH_WORKERS:-1 2 4}; do
  "$here/slurm-local.sh" start "$n" >/dev/null
  source "${RIG_SLURM_DIR:-/tmp/rig-slurm}/env"
  db="$tmp/b$n.db"
  "$rig" --db "$db" import-reference >/dev/null
  t0=$(date +%s.%N)
  "$rig" --db "$db" calibrate --seeds "$seeds" --texture loam --max-evals 1 --extraction-window-mm 0.5 \
      --set numerics.rayleigh_fraction=0.5 --set bed.particle_radius_m=0.008 --no-activate --name b \
      --executor slurm --campaign-root "$tmp/camp" --campaign "b$n" > "$tmp/b$n.log" 2>&1
  t1=$(date +%s.%N)
  line=$(grep -E "campaign b$n: [0-9]+ tasks; per task" "$tmp/b$n.log")
  tasks=$(sed -E 's/.*: ([0-9]+) tasks;.*/\1/' <<<"$line")
  run=$(sed -E 's/.*run ([0-9.]+) s,.*/\1/' <<<"$line")
  queue=$(sed -E 's/.*submit->start ([0-9.]+) s.*/\1/' <<<"$line")
  merge=$(sed -E 's/.*end->merge ([0-9.]+) s.*/\1/' <<<"$line")
  wall=$(echo "$t1 - $t0" | bc)
  printf "%-8s %-6s %-8.1f %-10.0f %-12s %-14s %-14s\n" "$n" "$tasks" "$wall" "$(echo "$tasks * 3600 / $wall" | bc -l)" "$run" "$queue" "$merge"
  "$here/slurm-local.sh" stop >/dev/null
done
