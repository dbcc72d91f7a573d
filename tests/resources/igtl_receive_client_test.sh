#!/usr/bin/env bash
# openigtlink-examples' ReceiveClient (built from its shipped source) receives the stream of
# `needlelab serve --mode stream`: every device type, the targets' names and the last status.
# Usage: igtl_receive_client_test.sh NEEDLELAB RECEIVE_CLIENT PHANTOM WORKDIR
set -euo pipefail
exe=$1 client=$2 phantom=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# The files exist before the job starts: sed must not race the job's redirections.
: >"$work/serve.out"; : >"$work/serve.err"
"$exe" serve --phantom "$phantom" --port 0 --wait-s 60 --controller mech --target 1 \
  >"$work/serve.out" 2>"$work/serve.err" &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
port=
for _ in $(seq 1 200); do
  port=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/serve.out")
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "serve did not start"; cat "$work/serve.err"; exit 1; }
# ReceiveClient reads until the server closes (then exits 0).
timeout 60 "$client" 127.0.0.1 "$port" >"$work/client.out" 2>&1
wait $server
trap - EXIT
cat "$work/serve.out"
fail=0
expect() {
  if ! grep -qF -- "$1" "$work/client.out"; then echo "ReceiveClient did not show: $1"; fail=1; fi
}
steps=$(sed -n 's/^goal after \([0-9]*\) steps.*/\1/p' "$work/serve.out")
[ -n "$steps" ] || { echo "serve did not reach the goal"; exit 1; }
transforms=$(grep -c "Receiving TRANSFORM data type." "$work/client.out" || true)
# NeedleTip, NeedleBase and Template at the start and at every step.
[ "$transforms" -eq $(( 3 * (steps + 1) )) ] || { echo "TRANSFORMs: $transforms, expected $(( 3 * (steps + 1) ))"; fail=1; }
polydata=$(grep -c "Receiving : POLYDATA" "$work/client.out" || true)
[ "$polydata" -eq $(( steps + 1 )) ] || { echo "POLYDATA NeedleShape: $polydata, expected $(( steps + 1 ))"; fail=1; }
expect "Receiving POINT data type."
expect " Name      : Target 1"
expect " GroupName : Targets"
expect "String: step=-1 state=running"
expect "String: step=$(( steps - 1 )) state=finished stop=goal"
expect " Error Name: goal"
exit $fail
