#!/usr/bin/env bash
# test_session.sh — the interactive session on a real terminal (tmux):
# expression printing, continuation lines, ';', _, TAB completion, help,
# Ctrl-C at the prompt and during a running loop, errors that leave the
# session alive, history written at once, Up-arrow recall, Ctrl-D, and the
# double Ctrl-C exit.  Polls the screen with a timeout, never fixed sleeps
# for results.
cd "$(dirname "$0")/.." || exit 2
if ! command -v tmux >/dev/null 2>&1; then
    echo "test_session.sh: tmux is not installed; the terminal tests were not run"
    exit 0
fi
VRSH=$(cd "$(dirname "${VRSH:-./vrsh}")" && pwd)/$(basename "${VRSH:-./vrsh}")
tmp=$(mktemp -d)
nsessions=0
T=
# each session gets its own tmux server: reusing one right after
# kill-server races with its shutdown
cleanup() {
    for k in $(seq 1 "$nsessions"); do tmux -L "vrsh-test-$$-$k" kill-server 2>/dev/null; done
    rm -rf "$tmp"
}
trap cleanup EXIT

pass() { echo "PASS session: $1"; }
fail() { echo "FAIL session: $1: $2"; echo "    screen:"; screen | tail -n 25 | sed 's/^/    | /'; }

screen() { $T capture-pane -p -J -S -300 -t s 2>/dev/null | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}'; }
# wait until readline shows an empty prompt on the last line (the terminal
# is in readline's mode then, so control keys go to readline)
wait_prompt() {
    local i=0
    while [ "$i" -lt 100 ]; do
        local last; last=$(screen | tail -n 1 | sed 's/ *$//')   # readline blanks with spaces
        [ "$last" = ">" ] && return 0
        sleep 0.05; i=$((i + 1))
    done
    return 1
}
# wait_for REGEX [SECONDS]: poll the screen until a line matches
wait_for() {
    local re=$1 limit=${2:-5} i=0
    while [ "$i" -lt $((limit * 20)) ]; do
        screen | grep -Eq -- "$re" && return 0
        sleep 0.05; i=$((i + 1))
    done
    return 1
}
count() { screen | grep -Ec -- "$1"; }
# wait_count REGEX N [SECONDS]: until at least N lines match
wait_count() {
    local i=0
    while [ "$i" -lt $((${3:-5} * 20)) ]; do
        [ "$(count "$1")" -ge "$2" ] && return 0
        sleep 0.05; i=$((i + 1))
    done
    return 1
}
keys() { $T send-keys -t s "$@"; }
# tmux takes an argument ending in ";" as a command separator: escape it
type_line() { local l=$1; [[ $l == *\; ]] && l="${l%;}\\;"; keys -l "$l"; keys Enter; }
# start_long LINE: type a line that runs long and return once it runs: the
# session writes a line to the history just before running it
start_long() {
    type_line "$1"
    local i=0
    while [ "$i" -lt 200 ] && [ "$(tail -n 1 "$tmp/history" 2>/dev/null)" != "$1" ]; do
        sleep 0.05; i=$((i + 1))
    done
    sleep 0.2
}
check() {  # NAME REGEX [SECONDS]
    if wait_for "$2" "${3:-5}"; then pass "$1"; else fail "$1" "no line matching /$2/"; fi
}
# check_new NAME REGEX N [SECONDS]: a line matching beyond the N there were
# (an earlier "interrupted" on the screen must not pass for the next one)
check_new() {
    if wait_count "$2" $(($3 + 1)) "${4:-5}"; then pass "$1"; else fail "$1" "no new line matching /$2/"; fi
}

start() {
    [ -n "$T" ] && $T kill-server 2>/dev/null
    nsessions=$((nsessions + 1))
    T="tmux -L vrsh-test-$$-$nsessions"
    $T -f /dev/null new-session -d -s s -x 110 -y 50 \
        "env HOME=$tmp VRSH_HISTORY=$tmp/history INPUTRC=/dev/null TERM=xterm $VRSH $*; echo EXIT=\$?; sleep 60"
}

# an old history longer than the limit: trimmed to 5000 lines at start
for i in $(seq 1 6000); do echo "old_line_$i"; done >"$tmp/history"
start
check "the banner and the prompt" '^vrsh [0-9.]+, the vehicle-road shell' 10
wait_for '^> $' || fail "first prompt" "no '> '"

type_line '12345 + 1'
check "an expression's value is printed" '^12346$'
type_line '{1, 2, x = {y = true}, s = "str"}'
check "tables are pretty-printed" '^\{1, 2, s = "str", x = \{y = true\}\}$'

type_line 'function sq(x)'
check "an incomplete chunk gives the secondary prompt" '^>> $'
type_line '  return x * x'
type_line 'end'
type_line 'sq(111)'
check "the continued chunk ran" '^12321$'

type_line 'v = 4321'
type_line 'v * 2;'
type_line '_ + 1'
check "';' suppresses printing and _ keeps the value" '^8643$'
if [ "$(count '^8642$')" -eq 0 ]; then pass "the ';' line printed nothing"; else fail "the ';' line printed nothing" "8642 shown"; fi

keys -l 'string.fo'; keys Tab
check "TAB completes a library field and adds (" '^> string\.format\($'
type_line '"<%d>", 77)'
check "the completed call runs" '^"<77>"$'

type_line 's = "abc"'
keys -l 's:up'; keys Tab
check "TAB completes a method through the string metatable" '^> s:upper\($'
type_line ')'
check "the completed method runs" '^"ABC"$'

keys -l 'f = io.open("tests/harn'; keys Tab
check "inside a string TAB completes file names" '^> f = io\.open\("tests/harness\.lua" ?$'
keys C-u

keys -l 'math.'; keys Tab Tab
check "TAB TAB lists the candidates by their last name" 'maxinteger +mininteger|mininteger.*maxinteger|maxinteger' 
if screen | grep -q 'math\.maxinteger'; then fail "candidates are listed without the table name" "math.maxinteger shown"; else pass "candidates are listed without the table name"; fi
keys C-u
type_line '"after-list"'
check "the prompt is usable after a listing" '^"after-list"$'

if "$VRSH" -q -e 'os.exit(type(road) == "table" and type(rawget(road, "flat")) == "function" and 0 or 1)'; then
    keys -l 'road.fl'; keys Tab
    check "TAB completes road.fl" '^> road\.flat\($'
    keys C-u
fi

if "$VRSH" -q -e 'os.exit(#vrsh.complete("road.is") == 1 and 0 or 1)'; then
    keys -l 'road.is'; keys Tab
    check "TAB completes road.is" '^> road\.iso8608\($'
    keys C-u
fi
if "$VRSH" -q -e 'T = truck.new(); os.exit(#vrsh.complete("T.KT") >= 2 and 0 or 1)' 2>/dev/null; then
    type_line 'tr = truck.new();'
    keys -l 'tr.KT'; keys Tab Tab
    check "t.KT TAB TAB lists the truck's parameters" 'KT1 +KT2'
    keys C-u
    keys -l 'tr:sc'; keys Tab
    check "TAB completes a truck method" '^> tr:scale\($'
    keys C-u
fi

# completion through an index, of option names, in strings, of file names
# given by absolute and ~ paths
mkdir -p "$tmp/dd" && touch "$tmp/dd/abc_profile.csv"
type_line 'rr = simulate(truck.new(), road.iso8608{length = 60}, {speed = 50}); tt = truck.new(); ro = road.iso8608{length = 80};'
wait_prompt
keys -l 'rr.axles[2].kdmax_p'; keys Tab
check "TAB completes after an index: rr.axles[2].kdmax_p" '^> rr\.axles\[2\]\.kdmax_peak$'
keys C-u
keys -l 'rr.axles[2].'; keys Tab Tab
check "TAB TAB lists an entry's fields" 'kdmax_peak +liftoff'
keys C-u
keys -l 'simulate(tt, ro, {sp'; keys Tab
check "TAB completes an option name of simulate, with ' = '" '^> simulate\(tt, ro, \{speed = *$'
keys C-u
keys -l 'road.iso8608{cl'; keys Tab
check "TAB completes an option of road.iso8608" '^> road\.iso8608\{class = *$'
keys C-u
keys -l 'rr:series("F2'; keys Tab Tab
check "TAB TAB in res:series(\" lists the record's columns" '^F2L +F2R *$'
keys C-u
keys -l 'help "simulate_b'; keys Tab
check "TAB completes a help topic and closes the string" '^> help "simulate_batch" *$'
keys C-u
keys -l "road.load(\"$tmp/dd/abc"; keys Tab
check "TAB completes an absolute file name in a string" "^> road\\.load\\(\"$tmp/dd/abc_profile\\.csv\" *\$"
keys C-u
keys -l 'road.load("~/dd/abc'; keys Tab
check "TAB completes a ~ file name in a string" '^> road\.load\("~/dd/abc_profile\.csv" *$'
keys C-u

type_line 'help "pp"'
check "help \"pp\" shows the manual's entry" 'Print each value readably, as the session does'
type_line 'help(vrsh.complete)'
check "help(function) finds the entry by value" 'Return the sorted array of the completions'
if command -v less >/dev/null 2>&1; then
    type_line 'vrsh.page(("paged line\n"):rep(200) .. "last paged line\n")'
    check "a text taller than the screen goes through the pager" '^:$'
    sleep 1.1
    keys C-c                                 # the pager's, not the session's
    keys q
    type_line '2468 + 1'
    check "after the pager the session goes on, Ctrl-C in it was the pager's" '^2469$'
fi
type_line 'help "nosuch_topic"'
check "an unknown topic says so" "no help for 'nosuch_topic'"

type_line 'error("oops-1")'
check "an error is printed" '^stdin:1: oops-1$'
type_line 'x = = 1'
check "a syntax error is printed" "unexpected symbol near '='"
type_line '777 * 2'
check "the session goes on after errors" '^1554$'

# Ctrl-C at the prompt: the typed text is dropped, a fresh prompt appears
keys -l 'partial_line_'
wait_for '^> partial_line_$' || fail "typed text shown" "not on the screen"
keys C-c
check "Ctrl-C at the prompt shows ^C" '^> partial_line_\^C$'
type_line '888 + 1'
check "the line after Ctrl-C runs alone" '^889$'
type_line 'for i = 1, 2 do'
wait_for '^>> $'
sleep 1.1                                   # keep the Ctrl-Cs more than a second apart
keys C-c
wait_prompt                                 # keys typed before the fresh prompt may be dropped with the chunk
type_line '999 + 1'
check "Ctrl-C drops a chunk being continued" '^1000$'

# Ctrl-C inside a reverse search leaves a clean prompt
sleep 1.1
keys C-r; keys -l '999'
wait_for "reverse-i-search" || fail "Ctrl-R searches" "no search prompt"
keys C-c
wait_prompt
type_line '4444 + 1'
check "Ctrl-C in a reverse search gives a clean prompt" '^> 4444 \+ 1$'
check "the line after the search runs" '^4445$'

# Ctrl-D in a continued chunk drops it, says what was missing, and stays
wait_prompt
type_line 'function unfinished()'
wait_for '^>> $'
keys C-d
check "Ctrl-D at '>>' shows what the chunk lacks" "^stdin:1: 'end' expected near <eof>$"
wait_prompt
type_line '5555 + 1'
check "the session goes on after Ctrl-D at '>>'" '^5556$'

# Ctrl-C while a Lua loop runs
sleep 1.1
start_long 'n = 0 while true do n = n + 1 end'
nint=$(count '^interrupted$')
keys C-c
check_new "Ctrl-C stops a running loop with 'interrupted'" '^interrupted$' "$nint"
type_line 'n > 1000, type(sq)'
check "variables are intact after the interrupt" '^true +"function"$'
sleep 1.1
start_long 'ok, e = pcall(function() while true do end end)'
nint=$(count '^interrupted$')
keys C-c
check_new "the interrupt is not swallowed by pcall in the running code" "^interrupted$" "$nint"
type_line 'ok == nil'
check "the assignment after the loop did not happen" '^true$'

# history: each line is in the file at once, Up recalls it
if grep -qx '777 \* 2' "$tmp/history" && grep -qx 'n = 0 while true do n = n + 1 end' "$tmp/history"; then
    pass "history lines are written at once"
else fail "history lines are written at once" "$(tail -n 5 "$tmp/history" 2>&1)"; fi
n=$(wc -l <"$tmp/history")
if [ "$n" -le 5100 ] && ! grep -qx old_line_1000 "$tmp/history" && grep -qx old_line_6000 "$tmp/history"; then
    pass "the history file is kept to the last 5000 lines"
else fail "the history file is kept to the last 5000 lines" "$n lines"; fi
if ! grep -q '^partial_line_' "$tmp/history"; then pass "a line dropped by Ctrl-C is not in the history"
else fail "a line dropped by Ctrl-C is not in the history" "it is"; fi
type_line '31 * 3'
wait_for '^93$'
keys Up
check "Up recalls the previous line" '^> 31 \* 3$'
keys C-u

# a long C computation, if the batch/simulate bindings can run one here
if "$VRSH" -q -e 'simulate(truck.new(), road.flat{length = 200}, {speed = 10, record = false})' >/dev/null 2>&1; then
    sleep 1.1
    start_long 'r2 = simulate(truck.new(), road.flat{length = 2e5}, {speed = 10, record = false})'
    nint=$(count '^(stdin:1: )?(simulate: )?interrupted')
    keys C-c
    if wait_count '^(stdin:1: )?(simulate: )?interrupted' $((nint + 1)) 20; then pass "Ctrl-C stops a simulation in C"
    else fail "Ctrl-C stops a simulation in C" "no 'interrupted' (or the simulation ended first)"; fi
    type_line 'r2 == nil, type(sq)'
    check "after the interrupted simulation the session and its variables are intact" '^true +"function"$'
fi

# a multi-line chunk is one history entry: Up recalls it whole
type_line 'function cube(x)'
type_line '  return x * x * x'
type_line 'end'
type_line 'cube(3)'
wait_for '^27$'
keys Up Up
check "Up recalls a multi-line chunk whole" '^  return x \* x \* x$'
keys Enter
type_line 'cube(4)'
check "the recalled chunk runs again" '^64$'
if grep -qx 'function cube(x)' "$tmp/history" && grep -q '^#[0-9]' "$tmp/history"; then
    pass "the history file keeps the chunk as one entry (after a time stamp)"
else fail "the history file keeps the chunk as one entry" "$(tail -n 6 "$tmp/history")"; fi

# a single simulate that runs longer than 2 s shows its progress: D
# simulated seconds take about 5 s of wall time on this build and machine
# (a fixed duration ran under 2 s once the one-run loop got faster)
if [ -z "${SKIP_SLOW:-}" ]; then
    type_line 'do local c = os.clock(); simulate(truck.new(), nil, {speed = 72, duration = 100, record = false}); D = math.max(1000, math.floor(500 / (os.clock() - c))) end'
    wait_prompt
    type_line 'long = simulate(truck.new(), nil, {speed = 72, duration = D, record = false})'
    check "a long simulate() shows a progress bar" 'simulate \(s\) \[[#.]+\] +[0-9]+/[0-9]+' 12
    wait_prompt
    type_line 'print("long-done", long.duration == D)'
    check "the run completes after its bar" '^long-done +true$' 60
fi

# a sweep's progress bar stays as it was when Ctrl-C stops it, and the one
# "interrupted" follows on the next line (no blank line, no traceback)
start_long 'rows = sweep.run{speeds = {40, 50, 60, 70}, seeds = 2, road = {length = 20000}}'
wait_for '^sweep \[' 5
nint=$(count '^interrupted$')
keys C-c
if wait_count '^interrupted$' $((nint + 1)) 10 && screen | grep -B1 '^interrupted$' | tail -n 2 | head -n 1 | grep -q '^sweep \[.*\^C$'; then
    pass "a sweep interrupted: its bar, then 'interrupted' on the next line"
else fail "a sweep interrupted: its bar, then 'interrupted' on the next line" "other form"; fi
if screen | grep -q "lua/sweep.lua"; then fail "no traceback into lua/sweep.lua" "shown"; else pass "no traceback into lua/sweep.lua"; fi

# Ctrl-D ends the session with status 0
wait_prompt
keys C-d
check "Ctrl-D leaves with status 0" '^EXIT=0$'

# Ctrl-C never ends the session: twice at the prompt, twice while code
# runs, twice while a road is generated (a long C path that polls)
start -q
wait_for '^> $' 10 || fail "second session" "no prompt"
if [ "$(count '^vrsh [0-9.]+, the vehicle')" -eq 0 ]; then pass "-q: no banner"; else fail "-q: no banner" "banner shown"; fi
keys -l 'abc'; keys C-c; sleep 0.1; keys C-c; keys C-c
type_line '6060 + 1'
check "three Ctrl-C at the prompt within a second: the session goes on" '^6061$'
start_long 'while true do end'
keys C-c; sleep 0.2; keys C-c
type_line '7070 + 1'
check "two Ctrl-C while code runs: interrupted, the session goes on" '^7071$'
if [ "$(count '^interrupted$')" -eq 1 ] && [ "$(count 'EXIT=')" -eq 0 ]; then
    pass "one 'interrupted' for the two presses, no exit"
else fail "one 'interrupted' for the two presses, no exit" "$(count '^interrupted$') lines"; fi
start_long 'big = road.iso8608{length = 2e6}'
t0=$(date +%s%N)
keys C-c
# (it polls between its steps: the longest, one FFT of 4e7 points, takes
# about 4 s; the whole road about 15 s)
if wait_count '^interrupted$' 2 12; then
    pass "Ctrl-C stops road.iso8608 of 2000 km within $(( ($(date +%s%N) - t0) / 1000000 )) ms"
else fail "Ctrl-C stops road.iso8608 of 2000 km" "not interrupted within 12 s"; fi
type_line 'big == nil, 8080 + 1'
check "after the interrupted road the session goes on, nothing assigned" '^true +8081$'
# a simulation interrupted shows the same single line, no position, no traceback
start_long 'r3 = simulate(truck.new(), nil, {speed = 72, duration = 50000, record = false})'
keys C-c
wait_count '^interrupted$' 3 10
if [ "$(count '^interrupted$')" -eq 3 ] && ! screen | grep -q 'stdin:1: interrupted\|stack traceback'; then
    pass "an interrupted simulate says 'interrupted' alone: no position, no traceback"
else fail "an interrupted simulate says 'interrupted' alone: no position, no traceback" "other form"; fi

# Ctrl-\ is the hard stop, typed at readline's prompt (raw mode): vrsh dies
# of SIGQUIT and the terminal's modes are those it found
nsessions=$((nsessions + 1))
$T kill-server 2>/dev/null
T="tmux -L vrsh-test-$$-$nsessions"
$T -f /dev/null new-session -d -s s -x 110 -y 50 \
    "stty -g >$tmp/stty.before; env HOME=$tmp VRSH_HISTORY=$tmp/history INPUTRC=/dev/null TERM=xterm $VRSH -q; echo EXIT=\$?; stty -g >$tmp/stty.after; sleep 60"
wait_for '^> $' 10 || fail "Ctrl-\\ session" "no prompt"
keys -l 'partial'
keys 'C-\'
check "Ctrl-\\ ends vrsh at once (SIGQUIT)" '^EXIT=131$'
if [ -s "$tmp/stty.before" ] && cmp -s "$tmp/stty.before" "$tmp/stty.after"; then pass "after Ctrl-\\ the terminal's modes are restored"
else fail "after Ctrl-\\ the terminal's modes are restored" "$(cat "$tmp/stty.before") vs $(cat "$tmp/stty.after" 2>&1)"; fi

# quitting the pager before the end of a text larger than the pipe (here a
# pager that reads one line) leaves the session alive: no death by SIGPIPE
export PAGER='head -1'
start -q
wait_for '^> $' 10 || fail "pager session" "no prompt"
type_line 'vrsh.page(string.rep("x\n", 100000)) print("still " .. "here")'
check "a pager quit early does not end the session" '^still here$'
unset PAGER
