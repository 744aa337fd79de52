#!/usr/bin/env bash
# bench/rest: the REST API's prediction speed while a campaign is writing to the same store.
#   bench/rest/rest_bench.sh [BUILD_DIR]        (default: build/, configured and built in Release if needed)
# 1. a small campaign (9 points, real solver) runs to completion, so the store holds its fitted surrogate;
# 2. `fsidoe serve` serves the store, and a second campaign (real solver, many short points) starts writing;
# 3. wrk (2 threads, 64 connections, 10 s) POSTs one point per request to the first campaign's
#    .../surrogates/thrust/predict, while the second campaign's points keep finishing;
# 4. a 10 000-point batch prediction is timed (median of 5);
# then every log is searched for "database is locked". Prints each figure with its ratio to the issue's
# bound (>= 5 000 requests/s, p99 <= 10 ms, no errors, batch <= 100 ms); exits 1 if one is missed.
# Everything it started is stopped by PID.
set -euo pipefail

source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(realpath -m "${1:-$source_dir/build}")"
duration="${REST_BENCH_SECONDS:-10}"

if [[ ! -x "$build/bin/fsidoe" || ! -x "$build/bin/fsi-solve" ]]; then
  cmake -S "$source_dir" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target fsidoe fsi-solve >/dev/null
fi
build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
if [[ "$build_type" != "Release" ]]; then
  echo "error: $build is a '$build_type' build; bench/rest measures Release" >&2
  exit 2
fi
fsidoe="$build/bin/fsidoe"
solver="$build/bin/fsi-solve"
for tool in wrk curl awk; do
  command -v "$tool" >/dev/null || { echo "error: $tool is not installed" >&2; exit 2; }
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_pml=ob1

work="$(mktemp -d /tmp/fsidoe-rest-bench-XXXXXX)"
db="$work/fsidoe.db"
serve_pid=""
writer_pid=""
stop_all() {
  if [[ -n "$writer_pid" ]] && kill -0 "$writer_pid" 2>/dev/null; then
    # The live runner stops its own solvers once the store says cancelled.
    "$fsidoe" cancel writer --db "$db" >/dev/null 2>&1 || true
    for _ in $(seq 100); do kill -0 "$writer_pid" 2>/dev/null || break; sleep 0.1; done
    kill "$writer_pid" 2>/dev/null || true
    wait "$writer_pid" 2>/dev/null || true
  fi
  if [[ -n "$serve_pid" ]]; then
    kill "$serve_pid" 2>/dev/null || true
    wait "$serve_pid" 2>/dev/null || true
  fi
  if [[ -z "${KEEP:-}" ]]; then rm -rf "$work"; else echo "kept: $work"; fi
}
trap stop_all EXIT

# $1 name, $2 training points, $3 cycles, $4 steps per cycle
campaign() {
  cat <<JSON
{"name": "$1", "case": "plunging_airfoil",
 "fixed": {"Re": 9000, "rho_star": 7.8, "h_a_star": 0.194, "nu": 0.3, "E_star": 2.1e10},
 "variables": [{"name": "St", "min": 0.075, "max": 0.4, "scale": "linear"},
               {"name": "h_s_star", "min": 5.6e-4, "max": 4.23e-3, "scale": "log"}],
 "design": {"method": "fccd", "training_points": $2, "test_points": 0, "seed": 1},
 "solver": {"fluid": {"model": "panel2d", "panels": 20}, "structure": {"model": "beam", "elements": 10},
            "coupling": {"method": "iqn-ils", "tolerance": 1e-6, "max_iterations": 200},
            "time": {"cycles": $3, "steps_per_cycle": $4, "average_last_cycles": 1},
            "ranks": 1, "timeout_s": 120},
 "objectives": ["thrust", "n_fsi"],
 "executor": {"backend": "local", "slots": 1, "retries": 3}}
JSON
}
campaign fitted 9 1 40 >"$work/fitted.json"
campaign writer 400 2 100 >"$work/writer.json"

echo "== $build: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$fsidoe" run "$work/fitted.json" --db "$db" --solver "$solver" --no-serve >"$work/fitted.out" 2>"$work/fitted.err" || {
  echo "error: the first campaign failed:" >&2; cat "$work/fitted.out" "$work/fitted.err" >&2; exit 1; }

"$fsidoe" serve --db "$db" --port 0 >"$work/serve.out" 2>"$work/serve.err" &
serve_pid=$!
url=""
for _ in $(seq 200); do
  url="$(sed -n 's/^.* info: serving \(http:[^ ]*\).*/\1/p' "$work/serve.out")"
  [[ -n "$url" ]] && break
  sleep 0.05
done
[[ -n "$url" ]] || { echo "error: fsidoe serve did not start:" >&2; cat "$work/serve.err" >&2; exit 1; }
predict="$url/api/campaigns/fitted/surrogates/thrust/predict"
one='{"points": [{"St": 0.2, "h_s_star": 0.001}]}'
# The first prediction fits the surrogate (or loads the version the server fitted by itself).
status="$(curl -s -o "$work/first.json" -w '%{http_code}' -H 'Content-Type: application/json' -d "$one" "$predict")"
[[ "$status" == 200 ]] || { echo "error: predict answered $status: $(cat "$work/first.json")" >&2; exit 1; }

done_count() {
  curl -s "$url/api/campaigns/writer" | sed -n 's/.*"counts":{[^}]*"done":\([0-9]*\).*/\1/p'
}
"$fsidoe" run "$work/writer.json" --db "$db" --solver "$solver" --no-serve >"$work/writer.out" 2>"$work/writer.err" &
writer_pid=$!
for _ in $(seq 400); do
  [[ "$(done_count)" -ge 1 ]] 2>/dev/null && break
  sleep 0.05
done
before="$(done_count)"
events_before="$(curl -s "$url/api/campaigns/writer" | sed -n 's/.*"last_event":\([0-9]*\).*/\1/p')"

wrk -t2 -c64 -d"${duration}s" --latency -s "$source_dir/bench/rest/predict.lua" "$predict" >"$work/wrk.out" 2>&1
after="$(done_count)"
events_after="$(curl -s "$url/api/campaigns/writer" | sed -n 's/.*"last_event":\([0-9]*\).*/\1/p')"
line="$(grep '^WRK ' "$work/wrk.out")" || { echo "error: wrk failed:" >&2; cat "$work/wrk.out" >&2; exit 1; }
field() { sed -n "s/.* $1=\([0-9]*\).*/\1/p" <<<"$line"; }

# 10 000 points over the design box, the median time of 5 requests after one warm-up.
awk 'BEGIN { printf "{\"points\": ["; for (i = 0; i < 10000; i++) { st = 0.075 + 0.325 * (i % 100) / 99;
             h = 5.6e-4 * exp(log(4.23e-3 / 5.6e-4) * int(i / 100) / 99);
             printf "%s{\"St\": %.6g, \"h_s_star\": %.6g}", (i ? ", " : ""), st, h } print "]}" }' >"$work/batch.json"
batch_times=()
# The server's CPU time per batch too (utime + stime of its process): the wall time on a shared machine
# also holds whatever else runs.
server_ticks() { awk '{ print $14 + $15 }' "/proc/$serve_pid/stat"; }
ticks_before=""
for i in 0 1 2 3 4 5; do
  [[ $i -eq 1 ]] && ticks_before="$(server_ticks)"
  out="$(curl -s -o "$work/batch.out" -w '%{http_code} %{time_total}' -H 'Content-Type: application/json' \
           --data-binary @"$work/batch.json" "$predict")"
  [[ "${out%% *}" == 200 ]] || { echo "error: the batch answered ${out%% *}: $(head -c 300 "$work/batch.out")" >&2; exit 1; }
  [[ $i -gt 0 ]] && batch_times+=("${out#* }")
done
batch_cpu_ms="$(( ($(server_ticks) - ticks_before) * 1000 / $(getconf CLK_TCK) / 5 ))"
batch_ms="$(printf '%s\n' "${batch_times[@]}" | sort -g | awk 'NR == 3 { printf "%.1f", $1 * 1000 }')"
batch_means="$(grep -o '"mean":\[[^]]*\]' "$work/batch.out" | tr ',' '\n' | wc -l)"

locked="$( (grep -rl 'database is locked' "$work" --include='*.err' --include='*.out' --include='*.log' || true) | wc -l)"

requests="$(field requests)"; duration_us="$(field duration_us)"
p50_us="$(field p50_us)"; p99_us="$(field p99_us)"; max_us="$(field max_us)"
errors_socket=$(( $(field connect) + $(field read) + $(field write) + $(field timeout) ))
errors_status="$(field status)"
awk -v n="$requests" -v us="$duration_us" -v p50="$p50_us" -v p99="$p99_us" -v max="$max_us" \
    -v sock="$errors_socket" -v st="$errors_status" -v b="$batch_ms" -v bn="$batch_means" -v bcpu="$batch_cpu_ms" \
    -v done_during="$((after - before))" -v events="$((events_after - events_before))" -v locked="$locked" '
BEGIN {
  rps = n / (us / 1e6)
  printf "predict, 1 point per request, wrk -t2 -c64 -d%ds, while campaign \"writer\" finished %d points (%d events):\n", us / 1e6 + 0.5, done_during, events
  printf "  %.0f requests/s        bound >= 5000   ratio %.2f  %s\n", rps, rps / 5000, (rps >= 5000 ? "ok" : "MISSED")
  printf "  p99 %.3f ms (p50 %.3f, max %.1f)  bound <= 10 ms  ratio %.3f  %s\n", p99 / 1000, p50 / 1000, max / 1000, p99 / 10000, (p99 <= 10000 ? "ok" : "MISSED")
  printf "  errors: %d socket, %d non-2xx   bound 0  %s\n", sock, st, (sock + st == 0 ? "ok" : "MISSED")
  printf "10 000-point batch: %.1f ms (median of 5, %d means; server CPU %d ms each)  bound <= 100 ms  ratio %.2f  %s\n", b, bn, bcpu, b / 100, (b <= 100 && bn == 10000 ? "ok" : "MISSED")
  printf "\"database is locked\" in %d log files  bound 0  %s\n", locked, (locked == 0 ? "ok" : "MISSED")
  printf "writing during the measurement: %s\n", (done_during > 0 ? "yes" : "NO (the bench is void)")
  exit (rps >= 5000 && p99 <= 10000 && sock + st == 0 && b <= 100 && bn == 10000 && locked == 0 && done_during > 0) ? 0 : 1
}'
