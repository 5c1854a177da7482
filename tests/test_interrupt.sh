#!/usr/bin/env bash
# test_interrupt.sh — Ctrl-C (SIGINT) while vrsh computes: a long simulate(),
# a parallel batch, a sweep and a plain Lua loop stop with the error
# "interrupted"; in a session (vrsh -i, fed through a FIFO so that we choose
# when each line arrives) every variable survives, no worker thread is left
# running and the next statements work; a script stops with exit status 1.
# Under `make check-asan` the same runs go through vrsh-debug, whose leak
# check at exit covers the interrupted paths.
cd "$(dirname "$0")/.." || exit 2
VRSH=$(cd "$(dirname "${VRSH:-./vrsh}")" && pwd)/$(basename "${VRSH:-./vrsh}")
tmp=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
export HOME=$tmp VRSH_HISTORY=$tmp/history
unset VRSH_INIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

# wait_for FILE TEXT [SECONDS]: until FILE contains TEXT
wait_for() {
    local i n=$(( ${3:-20} * 20 ))
    for ((i = 0; i < n; i++)); do grep -qF -- "$2" "$1" 2>/dev/null && return 0; sleep 0.05; done
    return 1
}
threads() { awk '/^Threads:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }

# ---- script mode: SIGINT during simulate() ends the script with status 1
cat >"$tmp/long.lua" <<'LUA'
io.stderr:write("running\n")
local res = simulate(truck.new(), nil, {speed = 72, duration = 50000, record = false})
print("not reached")
LUA
"$VRSH" -q "$tmp/long.lua" >"$tmp/out" 2>"$tmp/err" &
pid=$!
if wait_for "$tmp/err" running; then
    sleep 0.3; kill -INT "$pid"
    t0=$SECONDS
    wait "$pid"; rc=$?; pid=
    err=$(cat "$tmp/err")
    if [ $rc -eq 1 ] && [[ $err == *"long.lua:2: interrupted"* ]] && [[ $err == *"in function 'simulate'"* ]] \
        && ! grep -q reached "$tmp/out" && [ $((SECONDS - t0)) -le 5 ]; then
        pass "interrupt: SIGINT stops a script's simulate() with 'interrupted', exit 1"
    else
        fail "interrupt: SIGINT stops a script's simulate() with 'interrupted', exit 1" "rc=$rc err=[$err]"
    fi
else
    fail "interrupt: SIGINT stops a script's simulate() with 'interrupted', exit 1" "the script did not start: $(cat "$tmp/err")"
    kill -KILL "$pid"; pid=
fi

# interrupted_write NAME SCRIPT FILE SIGNAL-TEXT [SECONDS]: SCRIPT writes
# SIGNAL-TEXT to stderr, then writes FILE (arg[1]) with its line 3; SIGINT
# while it writes must end it with "SCRIPT:3: interrupted", exit 1, within
# 2 s, leaving neither FILE nor its temp file
interrupted_write() {
    local name=$1 script=$2 file=$3 text=$4 rc t0 err
    "$VRSH" -q "$tmp/$script" "$tmp/$file" >"$tmp/out" 2>"$tmp/err" &
    pid=$!
    if wait_for "$tmp/err" "$text" "${5:-20}"; then
        sleep 0.3; kill -INT "$pid"
        t0=$SECONDS
        wait "$pid"; rc=$?; pid=
        err=$(cat "$tmp/err")
        if [ $rc -eq 1 ] && [[ $err == *"$script:3: interrupted"* ]] && [ ! -e "$tmp/$file" ] \
            && [ -z "$(ls "$tmp" | grep -F "$file.tmp")" ] && [ $((SECONDS - t0)) -le 2 ]; then
            pass "$name"
        else
            fail "$name" "rc=$rc err=[$err] files=[$(ls "$tmp")]"
        fi
    else
        fail "$name" "the script did not start: $(cat "$tmp/err")"
        kill -KILL "$pid"; pid=
    fi
}

# ---- script mode: SIGINT while road:save writes a long text profile (200 km
# at 5 cm: 4e6 lines, seconds of writing) stops it
cat >"$tmp/save.lua" <<'LUA'
local r = road.iso8608{class = "C", length = 200000, dx = 0.05, seed = 1}
io.stderr:write("saving\n")
r:save(arg[1])
print("not reached")
LUA
interrupted_write "interrupt: SIGINT stops road:save, no file left" save.lua road.csv saving 120

# ---- script mode: SIGINT while result:csv writes a long record (600 s: ~3 s
# of writing) stops it
cat >"$tmp/csv.lua" <<'LUA'
local res = simulate(truck.new(), nil, {speed = 72, duration = 600})
io.stderr:write("writing\n")
res:csv(arg[1])
print("not reached")
LUA
interrupted_write "interrupt: SIGINT stops result:csv, no file left" csv.lua rec.csv writing

# ---- start-up: a SIGINT that arrives before the first command runs is not
# dropped (as in lua.c).  A big script takes ~0.5 s to compile, outside any
# call: SIGINT during the compile must interrupt the script as soon as it
# starts, not let it loop forever.
name="interrupt: SIGINT while the script is being compiled stops it at once"
{ echo 'local function never()'; yes 'x = {1, "two", 3.5, {4}}' | head -n 1500000; echo 'end'
  echo 'io.stderr:write("started\n")'; echo 'while true do end'; } >"$tmp/big.lua"
"$VRSH" -q "$tmp/big.lua" >"$tmp/out" 2>"$tmp/err" &
pid=$!
sleep 0.15; kill -INT "$pid"
for ((i = 0; i < 100; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
if kill -0 "$pid" 2>/dev/null; then
    fail "$name" "still running 5 s after the SIGINT (the interrupt was lost)"
    kill -KILL "$pid"; wait "$pid"; pid=
else
    wait "$pid"; rc=$?; pid=
    err=$(cat "$tmp/err")
    if [ $rc -eq 1 ] && [[ $err == *interrupted* ]] && [[ $err != *started* ]]; then pass "$name"
    else fail "$name" "rc=$rc err=[$err]"; fi
fi
rm -f "$tmp/big.lua"

# SIGINT right after vrsh's exec, at 0 to 18 ms: every try must end within
# 3 s, with "interrupted" (exit 1) or, when the signal beats the handler's
# installation, killed by SIGINT.  env --default-signal undoes the SIG_IGN
# that bash gives background jobs, which would hide the early signals; the
# signal waits for the exec (/proc/PID/comm), as bash's forked child would
# take it for itself.
name="interrupt: SIGINT right after start always ends vrsh -e 'while true do end'"
why= n_intr=0 n_killed=0 base=$(basename "$VRSH")
for ((k = 0; k < 10; k++)); do
    env --default-signal=INT "$VRSH" -q -e 'while true do end' >"$tmp/out" 2>"$tmp/err" &
    pid=$!
    for ((i = 0; i < 100000; i++)); do
        read -r comm <"/proc/$pid/comm" 2>/dev/null && [ "$comm" = "$base" ] && break
    done
    [ $k -gt 0 ] && sleep "0.0$((2 * k - 2))" 2>/dev/null
    [ $k -gt 5 ] && sleep 0.01
    kill -INT "$pid"
    for ((i = 0; i < 60; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
    if kill -0 "$pid" 2>/dev/null; then
        why="$why try $k: still running 3 s after the SIGINT;"
        kill -KILL "$pid"; wait "$pid"; pid=; continue
    fi
    wait "$pid"; rc=$?; pid=
    err=$(cat "$tmp/err")
    if [ $rc -eq 1 ] && [[ $err == *interrupted* ]]; then n_intr=$((n_intr + 1))
    elif [ $rc -eq 130 ] && [ -z "$err" ]; then n_killed=$((n_killed + 1))
    else why="$why try $k: rc=$rc err=[$err];"; fi
done
if [ -z "$why" ]; then pass "$name ($n_intr interrupted, $n_killed before the handler)"
else fail "$name" "$why"; fi

# ---- the session: vrsh -i reading a FIFO
trap '' PIPE          # if vrsh dies, writes to the FIFO fail instead of killing us
mkfifo "$tmp/in"
"$VRSH" -q -i <"$tmp/in" >"$tmp/sout" 2>"$tmp/serr" &
pid=$!
exec 3>"$tmp/in"
say() { printf '%s\n' "$1" >&3; }

# interrupt NAME MARKER: wait until MARKER is on stdout (the computation has
# started), send SIGINT, wait for the error on stderr
n_int=0 last_int=
interrupt() {
    local name=$1 marker=$2
    if ! wait_for "$tmp/sout" "$marker" 20; then fail "$name" "never started ($marker)"; return 1; fi
    sleep 0.3
    # two Ctrl-C within a second exit the session (vrsh(1)): keep them apart
    local now; now=$(date +%s%N)
    [ -n "$last_int" ] && [ $(( (now - last_int) / 1000000 )) -lt 1300 ] && sleep 1.3
    kill -INT "$pid"
    last_int=$(date +%s%N)
    n_int=$((n_int + 1))
    local i
    for ((i = 0; i < 200; i++)); do
        [ "$(grep -c 'interrupted' "$tmp/serr")" -ge $n_int ] && return 0
        sleep 0.05
    done
    fail "$name" "no 'interrupted' within 10 s: stderr [$(cat "$tmp/serr")]"
    return 1
}

say 'x = 42; t = truck.new{KT2 = 2e6}; r = road.iso8608{class = "C", length = 300, seed = 5}'
say 'base = simulate(t, r, {speed = 72, record = false}).axles[2].dlc'
say 'print("ready", #r)'
wait_for "$tmp/sout" "ready" 20 || fail "interrupt: session set-up" "no prompt: [$(cat "$tmp/sout")] [$(cat "$tmp/serr")]"
th0=$(threads "$pid")

# 1. a long simulate()
say 'print("sim-start"); res = simulate(t, nil, {speed = 72, duration = 50000, record = false}); print("sim-done")'
if interrupt "interrupt: simulate() in the session" sim-start; then
    say 'print("after-sim", x, t.KT2, res, simulate(t, r, {speed = 72, record = false}).axles[2].dlc == base)'
    if wait_for "$tmp/sout" "after-sim" 20 && grep -qF "after-sim	42	2000000.0	nil	true" "$tmp/sout" && ! grep -q sim-done "$tmp/sout"; then
        pass "interrupt: simulate() in the session stops; variables intact, the next run is identical"
    else
        fail "interrupt: simulate() in the session stops; variables intact, the next run is identical" "out [$(cat "$tmp/sout")] err [$(cat "$tmp/serr")]"
    fi
fi

# 2. a parallel batch: every worker stops, no thread is left
say 'jobs = {}; for k = 1, 8 do jobs[k] = {truck = t, speed = 30 + k, duration = 50000, record = false} end'
say 'print("batch-start"); rs = simulate_batch(jobs, {workers = 4, progress = false}); print("batch-done")'
if interrupt "interrupt: simulate_batch in the session" batch-start; then
    sleep 0.2
    th=$(threads "$pid")
    say 'print("after-batch", x, rs, #simulate_batch({{truck = t, road = r, speed = 50, record = false}, {truck = t, road = r, speed = 60, record = false}}, {workers = 2, progress = false}))'
    if wait_for "$tmp/sout" "after-batch" 30 && grep -qF "after-batch	42	nil	2" "$tmp/sout" && [ -n "$th" ] && [ "$th" = "$th0" ]; then
        pass "interrupt: simulate_batch stops every worker ($th thread(s) left, as before); the next batch works"
    else
        fail "interrupt: simulate_batch stops every worker; the next batch works" "threads $th (before $th0) out [$(cat "$tmp/sout")] err [$(cat "$tmp/serr")]"
    fi
fi

# 3. a sweep (Lua over simulate_batch)
say 'print("sweep-start"); rows = sweep.run{speeds = {40, 50, 60, 70}, seeds = 2, road = {length = 20000}, quiet = true, progress = false}; print("sweep-done")'
if interrupt "interrupt: sweep.run in the session" sweep-start; then
    say 'print("after-sweep", x, rows, #sweep.run{speeds = {50}, road = {length = 200}, progress = false})'
    if wait_for "$tmp/sout" "after-sweep" 30 && grep -qF "after-sweep	42	nil	1" "$tmp/sout" && ! grep -q sweep-done "$tmp/sout"; then
        pass "interrupt: sweep.run stops; the next sweep works"
    else
        fail "interrupt: sweep.run stops; the next sweep works" "out [$(cat "$tmp/sout")] err [$(cat "$tmp/serr")]"
    fi
fi

# 4. a pure Lua loop
say 'print("loop-start"); while true do x = x end'
if interrupt "interrupt: a Lua loop in the session" loop-start; then
    say 'print("after-loop", x)'
    if wait_for "$tmp/sout" "after-loop" 20 && grep -qF "after-loop	42" "$tmp/sout"; then
        pass "interrupt: a Lua loop stops; the session goes on"
    else
        fail "interrupt: a Lua loop stops; the session goes on" "out [$(cat "$tmp/sout")] err [$(cat "$tmp/serr")]"
    fi
fi

# 5. an interrupted res:csv leaves the whole file or none
say 'big = simulate(t, r, {speed = 72}); target = os.getenv("HOME") .. "/run.csv"'
# (one whole write first: on a slow build the signal may come before the
# loop's first write ends, and then there is rightly no file at all)
say 'big:csv(target); print("csv-start"); for i = 1, 1e9 do big:csv(target) end'
if interrupt "interrupt: res:csv in a loop" csv-start; then
    say 'f = io.open(target); n = 0; for _ in f:lines() do n = n + 1 end; f:close(); print("after-csv", n == big.recorded + 1)'
    left=$(ls -A "$tmp" | grep -c 'run\.csv.' )
    if wait_for "$tmp/sout" "after-csv" 20 && grep -qF "after-csv	true" "$tmp/sout" && [ "$left" -eq 0 ]; then
        pass "interrupt: res:csv interrupted leaves the complete file and no temp file"
    else
        fail "interrupt: res:csv interrupted leaves the complete file and no temp file" "temp files $left; out [$(cat "$tmp/sout")] err [$(cat "$tmp/serr")]"
    fi
fi

say 'print("bye")'
exec 3>&-
for ((i = 0; i < 100; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid"; rc=$?; pid=
if [ $rc -eq 0 ] && grep -q bye "$tmp/sout" && [ "$(grep -c interrupted "$tmp/serr")" -eq "$n_int" ]; then
    pass "interrupt: the session ends normally at end of input after $n_int interruptions"
else
    fail "interrupt: the session ends normally at end of input" "rc=$rc err [$(cat "$tmp/serr")]"
fi
