#!/usr/bin/env bash
# Runs the libFuzzer targets one after another under `nice -n 19` (the machine is shared: never in
# parallel) and prints, per target, its executions, crashes and sanitizer reports, then a summary
# table. Each target stops after SECONDS, or after RUNS executions when RUNS > 0.
#
#   run_fuzz.sh OUT_DIR SECONDS RUNS TARGET...
#
# Corpora live in OUT_DIR/corpus/<target> and grow from run to run. They are seeded, once, from
# tools/fuzz/seeds/<target>/ (hand-made), from OUT_DIR/make_seeds (encoder output, image crops)
# and from real logs and images in ../shared/data (or $LAGR_DATA_DIR), copied into build/, never
# into the repo; a data folder that is absent is skipped, saying so. Crashing inputs land in
# OUT_DIR/artifacts/<target>/; each becomes a regression test in test/<area>/ once fixed.
# A slow target gets SECONDS times its time_factor_of (below).
# Exit status: 0 when no target crashed or reported, 1 otherwise.
set -uo pipefail
out=$1 seconds=$2 runs=$3
shift 3
root=$(cd "$(dirname "$0")/../.." && pwd)
data=${LAGR_DATA_DIR:-$root/../shared/data}
seeds_made=$out/seeds
mkdir -p "$out/corpus" "$out/artifacts" "$out/logs"

# Largest input per target: small inputs keep a fuzzer fast; seeds are chosen below the limit.
max_len_of() {
  case $1 in
    png | pnm | jpeg_file | jpeg_mem | log_reader) echo 32768 ;;
    config | course) echo 8192 ;;
    calib | mip) echo 4096 ;;
    nmea | candump) echo 1024 ;;
    can) echo 1400 ;;
    *) echo 512 ;;
  esac
}

# Time per target: SECONDS, times this factor for the targets that run slowly by nature (each
# jpeg_file input goes through the file system four times and the corpus drifts toward large
# valid images, tens of ms each under ASan: ~1-2.4k exec/s against 10k+ for the others), so that
# RUNS executions fit in the time a run gives the others.
time_factor_of() {
  case $1 in
    jpeg_file) echo 5 ;;
    *) echo 1 ;;
  esac
}

have_data() {
  if [ -e "$data/$1" ]; then return 0; fi
  echo "  seeds: ../shared/data/$1 is absent, skipped"
  return 1
}

# Copies files of at most `max` bytes into the corpus (names prefixed so sources stay apparent).
add_files() {
  local dir=$1 prefix=$2 max=$3 f
  shift 3
  for f in "$@"; do
    [ -f "$f" ] || continue
    [ "$(stat -c %s "$f")" -le "$max" ] || continue
    cp -n "$f" "$dir/$prefix$(basename "$f")"
  done
}

# Cuts logs into pieces of about 1 kB at line ends (real traffic, fuzzer-sized).
add_log_pieces() {
  local dir=$1 prefix=$2 f
  shift 2
  for f in "$@"; do
    [ -f "$f" ] || continue
    head -c 32768 "$f" | split -C 1000 -d -a 3 - "$dir/$prefix$(basename "$f" .log)-"
  done
}

seed() {
  local t=$1 dir=$out/corpus/$1
  [ -e "$dir/.seeded" ] && return
  mkdir -p "$dir"
  [ -d "$root/tools/fuzz/seeds/$t" ] && cp -n "$root/tools/fuzz/seeds/$t"/* "$dir/" 2>/dev/null
  [ -d "$seeds_made/$t" ] && cp -n "$seeds_made/$t"/* "$dir/"
  case $t in
    nmea) have_data gpsd_nmea_logs && add_log_pieces "$dir" gpsd- "$data"/gpsd_nmea_logs/*.log ;;
    candump) have_data candump_vehicle_logs && add_log_pieces "$dir" vehicle- "$data"/candump_vehicle_logs/*.log ;;
    png)
      have_data middlebury2003_v2 && for s in cones teddy tsukuba venus; do
        add_files "$dir" "middlebury-$s-" 32768 "$data/middlebury2003_v2/$s"/*.png
      done
      have_data bsds_train400_gray && add_files "$dir" bsds- 16384 "$data"/bsds_train400_gray/test_0[0-4]*.png
      ;;
    calib)
      add_files "$dir" repo- 4096 "$root"/tools/pictures/calib/*.calib
      have_data orfd_offroad_sample && add_files "$dir" orfd- 4096 "$data"/orfd_offroad_sample/*/calib/*.txt
      ;;
    course) add_files "$dir" repo- 8192 "$root"/platform/sim/courses/*.course ;;
    config) add_files "$dir" repo- 8192 "$root"/src/app/lagr.conf ;;
  esac
  touch "$dir/.seeded"
}

if [ ! -e "$seeds_made/.done" ]; then
  rm -rf "$seeds_made"
  if [ -d "$data" ]; then "$out/make_seeds" "$seeds_made" "$data"; else
    echo "  seeds: ../shared/data is absent: real-data seeds skipped"
    "$out/make_seeds" "$seeds_made"
  fi && touch "$seeds_made/.done"
fi

rows=()
bad=0
for t in "$@"; do
  bin=$out/$t
  seed "$t"
  log=$out/logs/$t.log
  art=$out/artifacts/$t
  mkdir -p "$art"
  before=$(find "$art" -type f | wc -l)
  corpus_before=$(find "$out/corpus/$t" -type f ! -name .seeded | wc -l)
  t_seconds=$((seconds * $(time_factor_of "$t")))
  limit=(-max_total_time="$t_seconds")
  [ "$runs" -gt 0 ] && limit+=(-runs="$runs")
  echo "== fuzz $t (${t_seconds}s$([ "$runs" -gt 0 ] && echo " or $runs runs"), corpus $corpus_before inputs)"
  start=$(date +%s)
  # -rss_limit_mb: a leak or a runaway allocation is a finding, not a machine brought down.
  nice -n 19 "$bin" "${limit[@]}" -max_len="$(max_len_of "$t")" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$art/" "$out/corpus/$t" >"$log" 2>&1
  rc=$?
  elapsed=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(($(find "$art" -type f | wc -l) - before))
  reports=$(grep -cE 'ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)|runtime error:' "$log")
  invariants=$(grep -c 'lagr fuzz invariant broken' "$log")
  corpus_after=$(find "$out/corpus/$t" -type f ! -name .seeded | wc -l)
  if [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ] || [ "$reports" -gt 0 ]; then
    bad=1
    grep -E 'lagr fuzz invariant|ERROR: |runtime error:|SUMMARY|Test unit written|deadly signal|timeout' "$log" |
      head -8 | sed 's/^/  /'
  fi
  echo "  $t: ${execs:-?} executions in ${elapsed}s (${rate:-?}/s), corpus $corpus_before -> $corpus_after," \
    "crashes $crashes, sanitizer reports $reports, invariants broken $invariants (log: $log)"
  rows+=("$(printf '%-20s %12s %8s %7s %10s %8s %11s %10s' "$t" "${execs:-?}" "${rate:-?}" "$elapsed" \
    "$corpus_after" "$crashes" "$reports" "$invariants")")
done

echo
echo "fuzz summary (each target alone, nice -n 19):"
printf '%-20s %12s %8s %7s %10s %8s %11s %10s\n' target executions exec/s seconds corpus crashes "san.reports" invariants
printf '%s\n' "${rows[@]}"
if [ "$bad" -ne 0 ]; then
  echo "fuzz: FAILED: crashing inputs are in $out/artifacts/ (replay one: $out/TARGET FILE)"
  exit 1
fi
echo "fuzz: no crashes, no sanitizer reports"
