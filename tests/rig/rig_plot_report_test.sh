#!/bin/sh
# rig plot and rig report --measured on a database of trials written through db::Store
# (rig_test_make_trials: sandy loam 10 % x 3 trials, loam 20 % x 1, both paper-500, and
# sandy loam 10 % x 1 of paper-500-deep, 40 mm): valid SVG (xmllint), the peaks labelled, a
# PNG through rsvg-convert when it is installed, the measured table with SD and CV empty in
# the CSV and "–" in the text at n = 1, and both series of sandy loam 10 % (two methods at one
# condition) everywhere with their method; no calibration needed.
# Usage: rig_plot_report_test.sh RIG_BINARY MAKE_TRIALS_BINARY XMLLINT
set -u
rig="$1"; make_trials="$2"; xmllint="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$make_trials" "$tmp/lab.db" >/dev/null 2>&1 || fail "could not make the trial database"
r() { "$rig" --db "$tmp/lab.db" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; }

r plot 2 --out "$tmp/t2.svg"
[ "$rc" -eq 0 ] || fail "plot 2: exit $rc: $(cat "$tmp/err")"
"$xmllint" --noout "$tmp/t2.svg" || fail "plot 2: not well-formed XML"
grep -q 'class="peak"' "$tmp/t2.svg" || fail "plot 2: no peak marks"
grep -qF '>44.00 N at 30.0 mm<' "$tmp/t2.svg" || fail "plot 2: compressive peak not labelled"
grep -qF '>0.240 N at 23.8 mm<' "$tmp/t2.svg" || fail "plot 2: adhesive peak not labelled"

r plot 99 --out "$tmp/none.svg"
[ "$rc" -eq 1 ] || fail "plot of an unknown trial: exit $rc, want 1"
grep -q "no trial 99" "$tmp/err" || fail "plot 99: $(cat "$tmp/err")"
r plot 2 --out "$tmp/t2.pdf"
[ "$rc" -eq 2 ] || fail "plot --out .pdf: exit $rc, want 2"

if command -v rsvg-convert >/dev/null 2>&1; then
  r plot 2 --out "$tmp/t2.png"
  [ "$rc" -eq 0 ] || fail "plot 2 --out png: exit $rc: $(cat "$tmp/err")"
  head -c 8 "$tmp/t2.png" | od -An -c | grep -q 'P   N   G' || fail "plot 2 --out png: not a PNG"
fi
# Without rsvg-convert on PATH: a PNG is refused naming the package, an SVG still works.
PATH=/nonexistent "$rig" --db "$tmp/lab.db" plot 2 --out "$tmp/nopath.png" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -ne 0 ] || fail "PNG written without rsvg-convert"
grep -q "librsvg2-bin" "$tmp/err" || fail "no package named: $(cat "$tmp/err")"

r plot --series
[ "$rc" -eq 2 ] || fail "plot --series with three series: exit $rc, want 2"
grep -qF -- '--texture "sandy loam" --water 10 --speed 500 --method paper-500 ' "$tmp/err" || fail "series not listed: $(cat "$tmp/err")"
grep -qF -- '--texture "sandy loam" --water 10 --speed 500 --method paper-500-deep  (v1, 40 mm deep, 1 trial)' "$tmp/err" \
  || fail "the second method's series not listed: $(cat "$tmp/err")"
r plot --series --texture "Sandy Loam" --water 10 --out "$tmp/s.svg"
[ "$rc" -eq 2 ] || fail "plot --series matching two methods' series: exit $rc, want 2"
r plot --series --texture "Sandy Loam" --water 10 --method paper-500 --out "$tmp/s.svg"
[ "$rc" -eq 0 ] || fail "plot --series: exit $rc: $(cat "$tmp/err")"
"$xmllint" --noout "$tmp/s.svg" || fail "series: not well-formed XML"
[ "$(grep -c 'class="band"' "$tmp/s.svg")" -ge 2 ] || fail "series: no mean ± SD band"
grep -qF '>mean ± SD (n = 3)<' "$tmp/s.svg" || fail "series: band not in the legend"

r report --measured --out "$tmp/rep"
[ "$rc" -eq 0 ] || fail "report --measured: exit $rc: $(cat "$tmp/err")"
for f in index.html table10_measured_forces.csv trial_1.svg trial_2.svg trial_3.svg trial_4.svg trial_5.svg \
         series_sandy-loam_10pct_500mm-min_paper-500-v1.svg series_loam_20pct_500mm-min_paper-500-v1.svg \
         series_sandy-loam_10pct_500mm-min_paper-500-deep-v1.svg \
         fig_measured_adhesive_500mm_min.svg fig_measured_compressive_500mm_min.svg; do
  [ -s "$tmp/rep/$f" ] || fail "report --measured: no $f"
done
for f in "$tmp"/rep/*.svg; do "$xmllint" --noout "$f" || fail "$f: not well-formed XML"; done
"$xmllint" --html --noout "$tmp/rep/index.html" 2>/dev/null || fail "index.html does not parse"
grep -q 'href="trial_4.svg"' "$tmp/rep/index.html" || fail "index.html does not link trial_4.svg"
# Two methods at one condition: both series, each with its method, every trial of both.
grep -q 'href="trial_5.svg"' "$tmp/rep/index.html" || fail "index.html does not link trial_5.svg"
grep -q 'href="series_sandy-loam_10pct_500mm-min_paper-500-deep-v1.svg"' "$tmp/rep/index.html" \
  || fail "index.html does not link the paper-500-deep series"
grep -F '<td>paper-500-deep v1</td>' "$tmp/rep/index.html" | grep -qF '<td>40</td>' \
  || fail "HTML table: no paper-500-deep row with its depth"
grep -qF 'paper-500-deep v1 (40 mm deep)' "$tmp/rep/series_sandy-loam_10pct_500mm-min_paper-500-deep-v1.svg" \
  || fail "series figure does not name its method and depth"
grep -qF 'paper-500-deep v1 (40 mm deep)' "$tmp/rep/trial_5.svg" || fail "trial figure does not name its method and depth"
grep -qF '>paper-500-deep v1, 40 mm (n = 1, no SD)<' "$tmp/rep/fig_measured_adhesive_500mm_min.svg" \
  || fail "peak figure: no legend entry for the paper-500-deep series"
# n = 1 (loam 20 %): the legend does not promise an SD it cannot draw.
grep -qF '>paper-500 v1, 30 mm (n = 1, no SD)<' "$tmp/rep/fig_measured_adhesive_500mm_min.svg" \
  || fail "peak figure: n = 1 legend: $(grep -o '>paper-500[^<]*<' "$tmp/rep/fig_measured_adhesive_500mm_min.svg")"
grep -qF '>paper-500 v1, 30 mm (mean ± SD)<' "$tmp/rep/fig_measured_adhesive_500mm_min.svg" \
  || fail "peak figure: n = 3 legend: $(grep -o '>paper-500[^<]*<' "$tmp/rep/fig_measured_adhesive_500mm_min.svg")"
csv="$tmp/table.csv"
tr -d '\r' <"$tmp/rep/table10_measured_forces.csv" >"$csv"  # RFC 4180 ends lines with CRLF
head -n 1 "$csv" | grep -qF 'texture,water_content_pct,penetration_speed_mm_min,method,penetration_depth_mm,n,compressive_mean_n,compressive_sd_n,compressive_cv_pct,adhesive_mean_n,adhesive_sd_n,adhesive_cv_pct,source,trials' \
  || fail "CSV header: $(head -n 1 "$csv")"
grep -qF 'loam,20,500,paper-500 v1,30,1,65,,,0.899916,,,lab trials (n=1),4' "$csv" || fail "n = 1 row: SD/CV not empty: $(cat "$csv")"
grep -qE '^sandy loam,10,500,paper-500 v1,30,3,42,2,4\.7619,0\.2099[0-9]*,0\.0264[0-9]*,12\.59[0-9]*,lab trials \(n=3\),"1,2,3"$' "$csv" \
  || fail "n = 3 row: $(cat "$csv")"
grep -qE '^sandy loam,10,500,paper-500-deep v1,40,1,58,,,0\.3[0-9]*,,,lab trials \(n=1\),5$' "$csv" \
  || fail "the paper-500-deep series is not in the table: $(cat "$csv")"
[ "$(grep -c '^sandy loam,10,500,' "$csv")" -eq 2 ] || fail "sandy loam 10 %: want two rows: $(cat "$csv")"
grep -E '^loam ' "$tmp/out" | grep -qF '65.00          –     –' || fail "text table: no – at n = 1: $(cat "$tmp/out")"
grep -E '^sandy loam ' "$tmp/out" | grep -qF 'paper-500-deep v1  40' || fail "text table: no paper-500-deep row: $(cat "$tmp/out")"
grep -F '<td>loam</td>' "$tmp/rep/index.html" | grep -qF '<td>–</td>' || fail "HTML table: no – at n = 1"
grep -q "calibration" "$tmp/out" && fail "report --measured looked for a calibration: $(cat "$tmp/out")"
echo "ok"
