#!/usr/bin/env bash
# The installation as a user gets it (docs/architecture.md, "Installation"), in four steps run by ctest:
#   install_test.sh setup     BUILD_DIR PREFIX   cmake --install into a staging prefix, then moved to PREFIX
#   install_test.sh relocated BUILD_DIR PREFIX SOURCE_DIR
#                             from an unrelated directory, without FSIDOE_DATA_DIR: design of an installed
#                             campaign, run of a small one (the real fsi-solve), serve (the dashboard and
#                             Plotly), report; and no file of the prefix holds a path of the source or build tree
#   install_test.sh man       BUILD_DIR PREFIX   the installed man page lists every subcommand
#   install_test.sh consumer  BUILD_DIR PREFIX SOURCE_DIR
#                             tests/install/consumer built against the prefix with find_package(fsidoe), run
#   install_test.sh cleanup   BUILD_DIR PREFIX
# Installing builds nothing: ctest runs after the build.
set -euo pipefail
mode=$1 build=$(realpath "$2") prefix=$3

fail() {
  echo "install_test $mode: $*" >&2
  exit 1
}

case "$mode" in
setup)
  rm -rf "$prefix" "$prefix.staged"
  mkdir -p "$(dirname "$prefix")"
  cmake --install "$build" --prefix "$prefix.staged" >"$(dirname "$prefix")/install.log"
  # Moved after installing: nothing may depend on where it was installed.
  mv "$prefix.staged" "$prefix"
  ;;

relocated)
  source=$(realpath "$4")
  unset FSIDOE_DATA_DIR FSIDOE_SOLVER
  fsidoe=$prefix/bin/fsidoe
  work=$(mktemp -d "$(dirname "$prefix")/cwd-XXXXXX")
  server=""
  trap '[ -z "$server" ] || kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
  cd "$work"

  "$fsidoe" design "$prefix/share/fsidoe/campaigns/plunging-airfoil.json" --format csv >design.csv ||
    fail "fsidoe design of the installed plunging-airfoil.json failed"
  [ "$(wc -l <design.csv)" -ge 10 ] || fail "fsidoe design printed $(wc -l <design.csv) lines: $(cat design.csv)"

  # The reference campaign, coarse and short (as the integration tests run it): 9 points of one cycle.
  cat >small.json <<'JSON'
{
  "name": "small",
  "case": "plunging_airfoil",
  "fixed": {"Re": 9000, "rho_star": 7.8, "h_a_star": 0.194, "nu": 0.3, "E_star": 2.1e10},
  "variables": [
    {"name": "St", "min": 0.075, "max": 0.4, "scale": "linear"},
    {"name": "h_s_star", "min": 5.6e-4, "max": 4.23e-3, "scale": "log"}
  ],
  "design": {"method": "fccd", "training_points": 9, "test_points": 0, "seed": 1},
  "solver": {
    "fluid": {"model": "panel2d", "panels": 20},
    "structure": {"model": "beam", "elements": 10},
    "coupling": {"method": "iqn-ils", "tolerance": 1e-6, "max_iterations": 100},
    "time": {"cycles": 1, "steps_per_cycle": 40, "average_last_cycles": 1},
    "ranks": 1,
    "timeout_s": 240
  },
  "objectives": ["thrust", "n_fsi"],
  "surrogates": {"members": ["KRG", "PRS"], "weighting": "pws"},
  "executor": {"backend": "local", "slots": 2, "retries": 0}
}
JSON
  "$fsidoe" run small.json --db store.db --no-serve >run.log 2>&1 || fail "fsidoe run failed: $(cat run.log)"
  grep -q '"done": *9' <("$fsidoe" status --db store.db --json) ||
    fail "not every point is done: $("$fsidoe" status --db store.db --json)"

  "$fsidoe" serve --db store.db --port 0 >serve.log 2>&1 &
  server=$!
  for _ in $(seq 100); do
    url=$(sed -n 's/.*serving \(http:[^ ]*\) .*/\1/p' serve.log)
    [ -n "$url" ] && break
    kill -0 "$server" 2>/dev/null || fail "fsidoe serve ended: $(cat serve.log)"
    sleep 0.1
  done
  [ -n "$url" ] || fail "fsidoe serve printed no address: $(cat serve.log)"
  curl -fsS "$url/" >index.html || fail "GET $url/ failed"
  grep -q '/vendor/plotly.min.js' index.html || fail "the dashboard's index does not load Plotly: $(head -c 300 index.html)"
  curl -fsS "$url/vendor/plotly.min.js" >plotly.min.js || fail "GET $url/vendor/plotly.min.js failed"
  cmp -s plotly.min.js "$prefix/share/fsidoe/web/vendor/plotly.min.js" || fail "/vendor/plotly.min.js is not the installed Plotly"
  curl -fsS "$url/api/campaigns" | grep -q '"small"' || fail "GET $url/api/campaigns does not list the campaign"
  kill "$server"
  wait "$server" || true
  server=""

  "$fsidoe" report small --db store.db --out report.html >report.log 2>&1 || fail "fsidoe report failed: $(cat report.log)"
  grep -q '<title>fsidoe report: small</title>' report.html || fail "report.html has no title"
  [ "$(wc -c <report.html)" -gt "$(wc -c <"$prefix/share/fsidoe/web/vendor/plotly.min.js")" ] ||
    fail "report.html ($(wc -c <report.html) bytes) cannot hold Plotly"
  # The override, pointing nowhere: an error that names it.
  if FSIDOE_DATA_DIR="$work/nowhere" "$fsidoe" report small --db store.db --out r2.html 2>report.err; then
    fail "fsidoe report with FSIDOE_DATA_DIR pointing nowhere succeeded"
  fi
  grep -qF "error: FSIDOE_DATA_DIR=$work/nowhere is not fsidoe's data directory" report.err ||
    fail "fsidoe report with FSIDOE_DATA_DIR pointing nowhere said: $(cat report.err)"
  if FSIDOE_DATA_DIR="$work/nowhere" timeout 20 "$fsidoe" serve --db store.db --port 0 >/dev/null 2>serve.err; then
    fail "fsidoe serve with FSIDOE_DATA_DIR pointing nowhere succeeded"
  fi
  grep -qF "error: FSIDOE_DATA_DIR=$work/nowhere is not fsidoe's data directory" serve.err ||
    fail "fsidoe serve with FSIDOE_DATA_DIR pointing nowhere said: $(cat serve.err)"

  # Not a byte of the installation may name the trees it came from.
  for tree in "$source" "$build"; do
    held=$(grep -rlF "$tree" "$prefix" || true)
    [ -z "$held" ] || fail "these installed files hold the path $tree: $held"
  done
  ;;

man)
  page=$prefix/share/man/man1/fsidoe.1
  [ -f "$page" ] || fail "no man page $page: help2man was not found when CMake configured (setup.sh installs it)"
  rendered=$(MANWIDTH=200 man -l "$page" 2>&1) || fail "man -l $page failed: $rendered"
  commands=$("$prefix/bin/fsidoe" --help | sed -n '/^Subcommands:/,$s/^  \([a-z][a-z-]*\) .*/\1/p')
  [ -n "$commands" ] || fail "fsidoe --help lists no subcommands"
  for command in $commands; do
    grep -qE "^ +$command( |$)" <<<"$rendered" || fail "the man page does not list the subcommand $command"
  done
  ;;

consumer)
  source=$(realpath "$4")
  consumer=$(dirname "$prefix")/consumer
  rm -rf "$consumer"
  cmake -S "$source/tests/install/consumer" -B "$consumer" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null ||
    fail "the consumer project does not configure against $prefix"
  cmake --build "$consumer" >"$consumer.log" 2>&1 || fail "the consumer project does not build: $(cat "$consumer.log")"
  "$consumer/consumer" || fail "the consumer's prediction is off"
  ;;

cleanup)
  rm -rf "$(dirname "$prefix")"
  ;;

*)
  fail "unknown mode"
  ;;
esac
