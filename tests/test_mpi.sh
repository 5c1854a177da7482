#!/usr/bin/env bash
# test_mpi.sh — the cluster build (make MPI=1 -> ./vrsh-mpi) under mpirun:
# a sweep, a safe-speed search, a fleet and recorded batch jobs on 3 ranks
# equal the single-process run byte for byte; a failing job stops every rank
# with the same error and a non-zero status within seconds; SIGINT to mpirun
# stops every rank; only rank 0 writes files.  Without ./vrsh-mpi and mpirun
# there is nothing to test (make check's plain build); .ci/run builds both
# and sets VRSH_MPI_REQUIRED=1 so that their absence fails.
cd "$(dirname "$0")/.." || exit 2
MPIVRSH=${MPIVRSH:-./vrsh-mpi}
if [ ! -x "$MPIVRSH" ] || ! command -v mpirun >/dev/null; then
    if [ -n "${VRSH_MPI_REQUIRED:-}" ]; then echo "FAIL mpi: $MPIVRSH or mpirun missing"; exit 1; fi
    exit 0
fi
MPIRUN="mpirun --allow-run-as-root --oversubscribe"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
nfail=0
pass() { echo "PASS mpi: $1"; }
fail() { echo "FAIL mpi: $1"; nfail=$((nfail + 1)); }

"$MPIVRSH" -q tests/mpi/cluster.lua >"$tmp/one.txt" 2>"$tmp/one.err" || fail "single process: $(tail -3 "$tmp/one.err")"
for n in 2 3; do
    if $MPIRUN -n $n "$MPIVRSH" -q tests/mpi/cluster.lua >"$tmp/n$n.txt" 2>"$tmp/n$n.err"; then
        if cmp -s "$tmp/one.txt" "$tmp/n$n.txt" && [ "$(wc -l <"$tmp/one.txt")" -ge 20 ]; then
            pass "sweep, safe speed, fleet, records and batch minima on $n ranks equal one process bit for bit"
        else
            fail "$n ranks differ from one process: $(diff "$tmp/one.txt" "$tmp/n$n.txt" | head -5)"
        fi
    else
        fail "$n ranks failed: $(tail -5 "$tmp/n$n.err")"
    fi
done

# the plain build gives the same numbers too
if [ -x ./vrsh ] && ./vrsh -q tests/mpi/cluster.lua >"$tmp/plain.txt" 2>/dev/null && cmp -s "$tmp/one.txt" "$tmp/plain.txt"; then
    pass "the plain build agrees with the cluster build"
else
    fail "the plain build differs from the cluster build"
fi

out=$($MPIRUN -n 3 "$MPIVRSH" -q -e 'io.write(vrsh.rank(), "/", vrsh.size(), " ")' 2>&1)
case "$out" in *"0/3"*"1/3"*|*"1/3"*"0/3"*|*"2/3"*) pass "vrsh.rank() and vrsh.size() ($out)";; *) fail "rank/size: $out";; esac

# a failing job: the same error on every rank, a non-zero exit, quickly
cat >"$tmp/fail.lua" <<'EOF'
local jobs = {}
for i = 1, 7 do jobs[i] = { truck = truck.new(), road = road.iso8608 { class = "C", length = 150, seed = i }, speed = 60,
  dt = (i == 5 and 0.01 or nil) } end
simulate_batch(jobs)
EOF
start=$(date +%s)
$MPIRUN -n 3 "$MPIVRSH" -q "$tmp/fail.lua" >"$tmp/fail.out" 2>&1
rc=$?
took=$(( $(date +%s) - start ))
count=$(grep -c "simulate_batch: job 5: option 'dt' must be <=" "$tmp/fail.out")
if [ $rc -ne 0 ] && [ "$count" -eq 3 ] && [ $took -lt 20 ]; then
    pass "a failing job stops all 3 ranks with its error (status $rc, ${took} s)"
else
    fail "failing job: status $rc, $count ranks reported it, ${took} s: $(head -3 "$tmp/fail.out")"
fi

# SIGINT to mpirun stops every rank
cat >"$tmp/long.lua" <<'EOF'
local jobs = {}
for i = 1, 400 do jobs[i] = { truck = truck.new(), road = road.iso8608 { class = "C", length = 2000, seed = i }, speed = 60, record = false } end
simulate_batch(jobs, { progress = false })
EOF
$MPIRUN -n 3 "$MPIVRSH" -q "$tmp/long.lua" >"$tmp/long.out" 2>&1 &
mp=$!
sleep 3
kill -INT $mp 2>/dev/null
for _ in $(seq 1 40); do kill -0 $mp 2>/dev/null || break; sleep 0.25; done
if kill -0 $mp 2>/dev/null; then
    fail "mpirun still running 10 s after SIGINT"
    kill -9 $mp 2>/dev/null
else
    sleep 0.5
    left=$(pgrep -f "$tmp/long.lua" | wc -l)
    if [ "$left" -eq 0 ]; then pass "SIGINT to mpirun stops every rank"; else fail "$left ranks left after SIGINT"; fi
fi
wait $mp 2>/dev/null

# only rank 0 writes
cat >"$tmp/write.lua" <<EOF
local rows = sweep.run { classes = { "C" }, speeds = { 60 }, seeds = 1, road = { length = 150 }, progress = false }
report.csv(rows, "$tmp/r" .. vrsh.rank() .. ".csv")
report.json(rows, "$tmp/j" .. vrsh.rank() .. ".json")
plot.curves { curves = { { x = { 1, 2 }, y = { 1, 2 } } }, file = "$tmp/p" .. vrsh.rank() .. ".png" }
local res = simulate(truck.new("quarter"), road.iso8608 { class = "C", length = 150, seed = 1 }, { speed = 60 })
assert(res:csv("$tmp/s" .. vrsh.rank() .. ".csv") == "$tmp/s" .. vrsh.rank() .. ".csv")
EOF
$MPIRUN -n 3 "$MPIVRSH" -q "$tmp/write.lua" >/dev/null 2>&1
files=$(cd "$tmp" && ls r*.csv s*.csv j*.json p*.png 2>/dev/null | tr '\n' ' ')
if [ "$files" = "j0.json p0.png r0.csv s0.csv " ]; then pass "only rank 0 writes ($files)"; else fail "files written: $files"; fi
[ $nfail -eq 0 ]
