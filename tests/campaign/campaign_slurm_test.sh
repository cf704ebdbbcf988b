#!/usr/bin/env bash
# The Slurm executor against a real cluster (tools/scripts/slurm-local.sh start): a tiny
# calibration (loam, 2 seeds, one evaluation per condition, 0.5 mm extraction window, coarse
# beds) through Slurm equals the local one bit for bit; a failing worker and one killed by
# scancel are retried; a head node killed mid-campaign resumes and completes; a corrupt
# result file, an unwritable campaign folder and one the compute nodes do not see (under
# slurm-local.sh's head-only directory) are refused. Exit 77: skipped (no cluster).
set -uo pipefail
rig=$1
dir=${RIG_SLURM_DIR:-/tmp/rig-slurm}
[ -f "$dir/env" ] && source "$dir/env"
if ! timeout 5 sinfo -h >/dev/null 2>&1; then
  if [ "${RIG_REQUIRE_ALL:-}" = 1 ]; then echo "FAIL: no Slurm cluster (tools/scripts/slurm-local.sh start) and RIG_REQUIRE_ALL=1"; exit 1; fi
  echo "SKIP: no Slurm cluster (tools/scripts/slurm-local.sh start)"; exit 77
fi
tmp=$(mktemp -d /tmp/rig-campaign-test.XXXXXX)
head_pid=
cleanup() {
  [ -n "$head_pid" ] && kill -9 "$head_pid" 2>/dev/null
  for c in "$tmp"/camp/*/; do [ -d "$c" ] && "$rig" campaign --campaign-root "$tmp/camp" cancel "$(basename "$c")" >/dev/null 2>&1; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$tmp"
cheap=(calibrate --seeds 2 --texture loam --max-evals 1 --extraction-window-mm 0.5 --threads 2
       --set numerics.rayleigh_fraction=0.5 --set bed.particle_radius_m=0.008 --no-activate)
runs() { sqlite3 "$1" "select seed, printf('%!.17g %!.17g', compressive_n, adhesive_n) from simulation_runs order by id"; }
new_db() { "$rig" --db "$1" import-reference >/dev/null || fail "import-reference"; }
slurm=(--executor slurm --campaign-root "$tmp/camp" --retries 2)
cat > slow.sh <<SH
#!/bin/sh
sleep 2
exec "$rig" "\$@"
SH
chmod +x slow.sh

# 1. local and Slurm, bit for bit (every stored run's peaks; the calibrated values).
new_db local.db; new_db slurm.db
"$rig" --db local.db "${cheap[@]}" --name t > local.log 2>&1 || fail "local calibrate: $(tail -5 local.log)"
"$rig" --db slurm.db "${cheap[@]}" --name t "${slurm[@]}" --campaign bit > slurm.log 2>&1 || fail "slurm calibrate: $(tail -5 slurm.log)"
[ "$(runs local.db)" = "$(runs slurm.db)" ] || fail "runs differ: $(diff <(runs local.db) <(runs slurm.db) | head)"
[ -n "$(runs local.db)" ] || fail "no runs stored"
diff <(grep -E '^  loam' local.log) <(grep -E '^  loam' slurm.log) || fail "calibration tables differ"
echo "ok: local == slurm ($(runs slurm.db | wc -l) runs)"

# 2. A corrupt result file is refused, naming the file.
bad=$(ls "$tmp"/camp/bit/results/*.json | head -1)
head -c 100 "$bad" > "$bad.cut" && mv "$bad.cut" "$bad"
"$rig" --db slurm.db "${cheap[@]}" --name t2 "${slurm[@]}" --campaign bit > bad.log 2>&1 && fail "a corrupt result was accepted"
grep -q "result file '$bad' refused" bad.log || fail "no error naming $bad: $(tail -3 bad.log)"
echo "ok: corrupt result refused"

# 3. An unwritable campaign folder: refused before anything is submitted.
before=$(squeue -h | wc -l)
"$rig" --db slurm.db "${cheap[@]}" --name t3 --executor slurm --campaign-root /dev/null/camp > nw.log 2>&1 && fail "unwritable folder accepted"
grep -q "not writable" nw.log || fail "no 'not writable' error: $(tail -3 nw.log)"
[ "$(squeue -h | wc -l)" = "$before" ] || fail "jobs submitted for an unwritable folder"
echo "ok: unwritable folder refused"

# 3b. A folder only the head node sees (slurm-local.sh hides $RIG_SLURM_PRIVATE_DIR from the
# jobs): refused after the probe job, before any task is submitted.
if [ -n "${RIG_SLURM_PRIVATE_DIR:-}" ]; then
  hidden=$(mktemp -d "$RIG_SLURM_PRIVATE_DIR/camp.XXXXXX")
  "$rig" --db slurm.db "${cheap[@]}" --name t3b --executor slurm --campaign-root "$hidden" --campaign hid > hid.log 2>&1 && { rm -rf "$hidden"; fail "a folder the nodes do not see was accepted"; }
  grep -q "campaign folder '$hidden/hid' is not visible from the compute nodes (the probe job [0-9]* could not read $hidden/hid/.share-probe-" hid.log || { rm -rf "$hidden"; fail "no 'not visible' error: $(tail -3 hid.log)"; }
  jobs=$(python3 -c "import json;print(len(json.load(open('$hidden/hid/manifest.json'))['jobs']))")
  left=$(ls -A "$hidden/hid/rounds" | wc -l; ls -A "$hidden/hid" | grep -c share-probe)
  queued=$(squeue -h -n rig-hid | wc -l)
  rm -rf "$hidden"
  [ "$jobs" = 0 ] || fail "$jobs jobs in the manifest of a folder the nodes do not see"
  [ "$left" = "$(printf '0\n0')" ] || fail "a round file or the probe file was left behind"
  [ "$queued" = 0 ] || fail "task jobs queued for a folder the nodes do not see"
  echo "ok: folder the compute nodes do not see refused"
elif [ "${RIG_REQUIRE_ALL:-}" = 1 ]; then
  fail "RIG_SLURM_PRIVATE_DIR not set (slurm-local.sh start as root) and RIG_REQUIRE_ALL=1"
else
  echo "skip: not-shared folder (no RIG_SLURM_PRIVATE_DIR from slurm-local.sh)"
fi

# 4. Ctrl-C on the head node cancels what it submitted (scancel).
new_db int.db
"$rig" --db int.db "${cheap[@]}" --name t "${slurm[@]}" --campaign int --rig-binary "$tmp/slow.sh" > int.log 2>&1 &
head_pid=$!
for _ in $(seq 1 60); do [ -n "$(squeue -h -n rig-int)" ] && break; sleep 0.5; done
[ -n "$(squeue -h -n rig-int)" ] || fail "nothing queued for campaign int: $(tail -3 int.log)"
kill -INT $head_pid
wait $head_pid && fail "an interrupted calibration exited 0"
head_pid=
for _ in $(seq 1 20); do [ -z "$(squeue -h -n rig-int)" ] && break; sleep 0.5; done
[ -z "$(squeue -h -n rig-int)" ] || fail "jobs left after Ctrl-C: $(squeue -h -n rig-int)"
grep -q '"state": "cancelled"' camp/int/manifest.json || fail "manifest not cancelled"
echo "ok: Ctrl-C cancelled the campaign's jobs"

# 5. Retries: the first worker to start fails (exit 1), the second sleeps until scancel.
cat > flaky.sh <<SH
#!/bin/sh
if mkdir "$tmp/failed-once" 2>/dev/null; then echo "flaky: failing on purpose" >&2; exit 1; fi
if mkdir "$tmp/hung-once" 2>/dev/null; then echo "\${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID}" > "$tmp/hung.id"; sleep 300; fi
exec "$rig" "\$@"
SH
chmod +x flaky.sh
new_db retry.db
"$rig" --db retry.db "${cheap[@]}" --name t "${slurm[@]}" --campaign retry --rig-binary "$tmp/flaky.sh" > retry.log 2>&1 &
head_pid=$!
for _ in $(seq 1 60); do [ -s hung.id ] && break; sleep 0.5; done
[ -s hung.id ] || fail "the hung worker never started: $(tail -5 retry.log)"
scancel "$(cat hung.id)"
wait $head_pid || fail "retry calibrate: $(tail -5 retry.log)"
head_pid=
[ "$(grep -c 'submitting it again' retry.log)" = 2 ] || fail "expected 2 resubmissions: $(grep -i again retry.log)"
[ "$(runs local.db)" = "$(runs retry.db)" ] || fail "retried runs differ from local"
echo "ok: failed and cancelled tasks retried"

# 6. Head node killed mid-campaign; resume collects what finished, completes, and stores
# each run once.
new_db resume.db
"$rig" --db resume.db "${cheap[@]}" --name t "${slurm[@]}" --campaign res --rig-binary "$tmp/slow.sh" > res1.log 2>&1 &
head_pid=$!
for _ in $(seq 1 120); do [ "$(ls camp/res/results 2>/dev/null | wc -l)" -ge 3 ] && break; sleep 0.5; done
kill -9 $head_pid; wait $head_pid 2>/dev/null; head_pid=
done_before=$(ls camp/res/results | wc -l)
"$rig" campaign --campaign-root "$tmp/camp" show res | grep -q "running" || fail "show: not running after the kill"
"$rig" campaign --campaign-root "$tmp/camp" resume res > res2.log 2>&1 || fail "resume: $(tail -5 res2.log)"
grep -q "resuming" res2.log || fail "resume did not reopen the campaign"
diff <(grep -E '^  loam' local.log) <(grep -E '^  loam' res2.log) || fail "resumed calibration differs from local"
# Each run stored once: the first attempt's runs are not in the database next to the resumed ones.
[ "$(runs resume.db)" = "$(runs local.db)" ] || fail "resumed runs differ from local ($(sqlite3 resume.db 'select count(*) from simulation_runs') stored, $(runs local.db | wc -l) expected): $(diff <(runs local.db) <(runs resume.db) | head -5)"
# Tasks: the penetration replays of the stiffness fit and the whole runs, 2 seeds each.
tasks=$(ls camp/res/results | wc -l)
[ "$tasks" -ge 8 ] || fail "only $tasks results after the resume"
submitted=$(python3 -c "import json;print(sum(j['tasks'] for j in json.load(open('camp/res/manifest.json'))['jobs']))")
[ "$submitted" -lt $((tasks + done_before)) ] || fail "resume submitted finished tasks again ($submitted elements for $tasks tasks, $done_before done before)"
"$rig" campaign --campaign-root "$tmp/camp" list | grep -E "^res +done +tasks $tasks +done $tasks" || fail "list: $("$rig" campaign --campaign-root "$tmp/camp" list)"
echo "ok: killed head resumed ($done_before results before the kill, $submitted elements submitted in all)"
