#!/usr/bin/env bash
# `needlelab serve --mode loop` closed by the test robot (a process of its own): the command
# line reaches the goal as the run in process does (`needlelab` prints the same steps and
# error for the robot's needle), a measurement that never comes stops it with a STATUS, and
# bad options are refused naming them.
# Usage: igtl_serve_loop_test.sh NEEDLELAB ROBOT PHANTOM WORKDIR
set -euo pipefail
exe=$1 robot=$2 phantom=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail=0

start_server() {  # start_server NAME ARGS...: runs serve in the background, sets $port and $server
  local name=$1; shift
  # The files exist before the job starts: sed must not race the job's redirections.
  : >"$work/$name.out"; : >"$work/$name.err"
  "$exe" serve --phantom "$phantom" --port 0 --wait-s 60 "$@" >"$work/$name.out" 2>"$work/$name.err" &
  server=$!
  port=
  for _ in $(seq 1 200); do
    port=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/$name.out")
    [ -n "$port" ] && return 0
    sleep 0.05
  done
  echo "serve did not start"; cat "$work/$name.err"; kill $server; exit 1
}

# The loop closed by the robot.
start_server loop --mode loop --controller mech --target 2 --task path --steps "$work/loop-steps.csv"
timeout 60 "$robot" "$port" "$phantom" >"$work/robot.out"
status=0; wait $server || status=$?
cat "$work/loop.out" "$work/robot.out"
[ $status -eq 0 ] || { echo "serve --mode loop exited $status"; cat "$work/loop.err"; fail=1; }
steps=$(sed -n 's/^goal after \([0-9]*\) steps.*/\1/p' "$work/loop.out")
[ -n "$steps" ] || { echo "the loop did not reach the goal"; fail=1; }
grep -qx "commands $(( steps + 1 ))" "$work/robot.out" || { echo "robot: not $(( steps + 1 )) commands"; fail=1; }
grep -q "^status 1 goal " "$work/robot.out" || { echo "robot: no final STATUS goal"; fail=1; }
# The run as served is recorded: the start and every step, the last one at the goal.
[ "$(wc -l <"$work/loop-steps.csv")" -eq $(( steps + 2 )) ] || { echo "--steps: not $(( steps + 2 )) lines"; fail=1; }
tail -n 1 "$work/loop-steps.csv" | grep -q ",goal$" || { echo "--steps: the last step is not at the goal"; fail=1; }

# A client that connects and never measures: stopped after --timeout-s, exit status 3.
start_server timeout --mode loop --timeout-s 0.3
exec 3<>"/dev/tcp/127.0.0.1/$port"
status=0; wait $server || status=$?
exec 3>&-
[ $status -eq 3 ] || { echo "a silent client: exit $status, not 3"; fail=1; }
grep -q "serve: no TipMeasured within 0.3 s" "$work/timeout.err" || { echo "no timeout message"; cat "$work/timeout.err"; fail=1; }
grep -q "^safety-abort after 0 steps" "$work/timeout.out" || { echo "the run was not recorded as stopped"; cat "$work/timeout.out"; fail=1; }

# Bad options, named.
check_usage() {  # check_usage EXPECTED ARGS...
  local expected=$1; shift
  local status=0
  "$exe" serve "$@" >"$work/usage.out" 2>"$work/usage.err" || status=$?
  [ $status -eq 2 ] && grep -qF -- "$expected" "$work/usage.err" ||
    { echo "serve $*: exit $status, expected 2 and '$expected'"; cat "$work/usage.err"; fail=1; }
}
check_usage "--mode: 'fast' is not a mode (stream or loop)" --mode fast
check_usage "--port: must be at most 65535" --port 70000
check_usage "--timeout-s: must be more than 0 s" --timeout-s 0
check_usage "--phantom and --session: give one of them" --phantom "$phantom" --session x.nlsession
check_usage "--target: the phantom has no target 99" --target 99
exit $fail
