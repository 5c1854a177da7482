#!/usr/bin/env bash
# test_cli.sh — the vrsh command line, driven for real: options, exit
# statuses, script errors with tracebacks, VRSH_INIT, -l, stdin as a script,
# and the session's evaluation rules through a pipe (vrsh -i < input).
cd "$(dirname "$0")/.." || exit 2
VRSH=$(cd "$(dirname "${VRSH:-./vrsh}")" && pwd)/$(basename "${VRSH:-./vrsh}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export HOME=$tmp VRSH_HISTORY=$tmp/history
unset VRSH_INIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
# run NAME ARGS... : runs vrsh with stdin from $IN (default /dev/null),
# leaves $out, $err, $rc
run() {
    "$VRSH" "$@" <"${IN:-/dev/null}" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
}
expect() {  # NAME CONDITION-DESCRIPTION: evaluates "$3" as a test
    if eval "$3"; then pass "$1"; else fail "$1" "$2 (rc=$rc, out=[$out], err=[$err])"; fi
}

run -v
expect "cli: -v prints the version" "want 'vrsh 0.1.0 (Lua 5.4...)' and 0" \
    '[ $rc -eq 0 ] && [[ $out =~ ^vrsh\ [0-9]+\.[0-9]+\.[0-9]+\ \(Lua\ 5\.4 ]] && [ -z "$err" ]'
run --version
expect "cli: --version" "same as -v" '[ $rc -eq 0 ] && [[ $out == vrsh\ * ]]'

run -h
expect "cli: -h prints the usage on stdout, exit 0" "usage on stdout" \
    '[ $rc -eq 0 ] && [[ $out == usage:\ vrsh* ]] && [[ $out == *"-l [G=]MOD"* ]] && [ -z "$err" ]'
run --help
expect "cli: --help" "usage" '[ $rc -eq 0 ] && [[ $out == usage:* ]]'

run -x
expect "cli: a bad option prints the usage on stderr, exit 2" "unrecognized option" \
    '[ $rc -eq 2 ] && [ -z "$out" ] && [[ $err == "vrsh: unrecognized option '\''-x'\''"* ]] && [[ $err == *usage:* ]]'
run --frobnicate
expect "cli: a bad long option, exit 2" "exit 2" '[ $rc -eq 2 ] && [[ $err == *"'\''--frobnicate'\''"* ]]'
run -e
expect "cli: -e without its chunk, exit 2" "needs an argument" \
    '[ $rc -eq 2 ] && [[ $err == *"option '\''-e'\'' needs an argument"* ]]'
run -l
expect "cli: -l without its module, exit 2" "needs an argument" '[ $rc -eq 2 ]'
run -e ''
expect "cli: -e '' runs the empty chunk, exit 0" "exit 0, no output" '[ $rc -eq 0 ] && [ -z "$out" ] && [ -z "$err" ]'
run -l ''
expect "cli: -l '' names no module, exit 2" "needs an argument" '[ $rc -eq 2 ] && [[ $err == *"needs an argument"* ]]'
run -qx
expect "cli: options do not combine (-qx is unknown)" "exit 2" '[ $rc -eq 2 ]'

cat >"$tmp/args.lua" <<'LUA'
print(arg[0], arg[1], arg[2], #arg, select("#", ...), ...)
print(arg[-1], arg[-2] ~= nil)
LUA
run -q "$tmp/args.lua" a "b c"
expect "cli: a script gets arg and ... as in lua" "arg table" \
    '[ $rc -eq 0 ] && [ "$out" = "$(printf "%s\ta\tb c\t2\t2\ta\tb c\n-q\ttrue" "$tmp/args.lua")" ]'

run -q -- "$tmp/args.lua" -x
expect "cli: -- ends the options; the script's own options pass through" "arg[1] = -x" \
    '[ $rc -eq 0 ] && [[ $out == "$tmp/args.lua	-x	"* ]]'

cat >"$tmp/err.lua" <<'LUA'
local function inner(x)
  error("boom " .. x)
end
local function outer() inner(42) end
outer()
LUA
run "$tmp/err.lua"
first=$(head -n 1 "$tmp/err")
expect "cli: an uncaught error: 'vrsh: FILE:LINE: message', exit 1" "first line $first" \
    '[ $rc -eq 1 ] && [ "$first" = "vrsh: $tmp/err.lua:2: boom 42" ]'
expect "cli: the error has a traceback through the functions" "traceback" \
    'grep -q "^stack traceback:" "$tmp/err" && grep -q "err.lua:2: in .*inner" "$tmp/err" && grep -q "err.lua:4: in .*outer" "$tmp/err" && grep -q "err.lua:5: in main chunk" "$tmp/err"'

printf 'x = = 1\n' >"$tmp/syntax.lua"
run "$tmp/syntax.lua"
expect "cli: a syntax error in a script, exit 1" "vrsh: FILE:1:" \
    '[ $rc -eq 1 ] && [[ $err == "vrsh: $tmp/syntax.lua:1: unexpected symbol near '\''='\''"* ]]'

run "$tmp/nosuch.lua"
expect "cli: a missing script, exit 1" "cannot open" '[ $rc -eq 1 ] && [[ $err == "vrsh: cannot open $tmp/nosuch.lua"* ]]'

run -e 'error({})'
expect "cli: a non-string error object" "(error object is a table value)" \
    '[ $rc -eq 1 ] && [[ $err == "vrsh: (error object is a table value)"* ]]'
run -e 'error(setmetatable({}, {__tostring = function() return "custom" end}))'
expect "cli: an error object with __tostring" "custom" '[ $rc -eq 1 ] && [ "$err" = "vrsh: custom" ]'

run -e 'os.exit(3)'
expect "cli: os.exit sets the status" "3" '[ $rc -eq 3 ]'

run -e 'x = 6' -e 'print(x * 7)'
expect "cli: -e chunks run in order, no session without -i" "42" '[ $rc -eq 0 ] && [ "$out" = 42 ]'
run -e 'x = ' 
expect "cli: a bad -e chunk, exit 1" "(command line):1:" '[ $rc -eq 1 ] && [[ $err == "vrsh: (command line):1:"* ]]'

printf 'print(1 + 1)\nprint(select("#", ...), arg[0])\n' >"$tmp/in.lua"
IN=$tmp/in.lua run
expect "cli: stdin that is not a terminal runs as a script" "2" '[ $rc -eq 0 ] && [ "$out" = "$(printf "2\n0\tnil")" ]'
IN=$tmp/in.lua run -q - p q
expect "cli: '-' runs stdin with arguments" "2 / 2 -" '[ $rc -eq 0 ] && [ "$out" = "$(printf "2\n2\t-")" ]'
printf 'print("a")\nerror("bad line")\nprint("b")\n' >"$tmp/in2.lua"
IN=$tmp/in2.lua run
expect "cli: an error in a script from stdin: stdin:LINE, exit 1" "stdin:2:" \
    '[ $rc -eq 1 ] && [ "$out" = a ] && [[ $err == "vrsh: stdin:2: bad line"* ]]'

VRSH_INIT='init_ran = 5' run -e 'print(init_ran)'
expect "cli: VRSH_INIT code runs first" "5" '[ $rc -eq 0 ] && [ "$out" = 5 ]'
printf 'init_file = "yes"\n' >"$tmp/init.lua"
VRSH_INIT="@$tmp/init.lua" run -e 'print(init_file)'
expect "cli: VRSH_INIT=@file runs the file" "yes" '[ $rc -eq 0 ] && [ "$out" = yes ]'
VRSH_INIT='init_ran = 5' run -E -e 'print(init_ran)'
expect "cli: -E ignores VRSH_INIT" "nil" '[ $rc -eq 0 ] && [ "$out" = nil ]'
VRSH_INIT='error("in init")' run -e 'print("not reached")'
expect "cli: an error in VRSH_INIT stops vrsh, exit 1" "VRSH_INIT:1:" \
    '[ $rc -eq 1 ] && [ -z "$out" ] && [[ $err == "vrsh: VRSH_INIT:1: in init"* ]]'

mkdir -p "$tmp/mods/pkg"
printf 'return { x = 17 }\n' >"$tmp/mods/mymod.lua"
printf 'return { y = 18 }\n' >"$tmp/mods/pkg/sub.lua"
LUA_PATH="$tmp/mods/?.lua" run -l mymod -l pkg.sub -l g=mymod -e 'print(mymod.x, sub.y, g.x)'
expect "cli: -l MOD, -l a.b (global b) and -l G=MOD" "17 18 17" '[ $rc -eq 0 ] && [ "$out" = "$(printf "17\t18\t17")" ]'
run -l nosuch_module_xyz
expect "cli: -l of a missing module, exit 1" "not found" '[ $rc -eq 1 ] && [[ $err == *"module '\''nosuch_module_xyz'\'' not found"* ]]'

run -e 'print(vrsh.version, vrsh.quiet, vrsh.interactive)'
expect "cli: the vrsh table: version, quiet, interactive" "0.1.0 false false" \
    '[ "$out" = "$(printf "0.1.0\tfalse\tfalse")" ]'
run -q -e 'print(vrsh.quiet)'
expect "cli: -q sets vrsh.quiet" "true" '[ "$out" = true ]'
printf 'print(vrsh.interactive)\n' >"$tmp/i.lua"
IN=/dev/null run -q -i "$tmp/i.lua"
expect "cli: with -i, vrsh.interactive is true while the script runs" "true" '[ $rc -eq 0 ] && [ "$out" = true ]'

printf 'left = 41\nerror("mid-script")\n' >"$tmp/fails.lua"
printf 'left + 1\n' >"$tmp/after.in"
IN=$tmp/after.in run -q -i "$tmp/fails.lua"
expect "cli: with -i a failing script is reported and the session still starts" "42 after the error" \
    '[ $rc -eq 0 ] && [ "$out" = 42 ] && [[ $err == "vrsh: $tmp/fails.lua:2: mid-script"* ]]'

# the session's rules, through a pipe
cat >"$tmp/session.in" <<'LUA'
x = 20
x + 1
{1, 2, {a = "s"}}
x;
_
t = {
  1,
  2 }
#t
f = function(a)
  return a * 2
end
f(21)
"two\nlines"
1, "s", nil
error("boom")
local function g() error("deep") end g()
foo bar
x
string.rep()
for i = 1, 2 do print("i", i) end
return 7
LUA
IN=$tmp/session.in run -q -i
want=$(cat <<'EOF2'
21
{1, 2, {a = "s"}}
20
2
42
two
lines
1	"s"	nil
20
i	1
i	2
7
EOF2
)
expect "cli: session from a pipe: values printed, ';' silent, _ kept, chunks continued" "printed values" \
    '[ $rc -eq 0 ] && [ "$out" = "$want" ]'
wanterr=$(cat <<'EOF2'
stdin:1: boom
stdin:1: deep
stack traceback:
	stdin:1: in local 'g'
stdin:1: syntax error near 'bar'
stdin:1: bad argument #1 to 'rep' (string expected, got no value)
EOF2
)
expect "cli: session errors are printed and the session goes on" "errors" '[ "$err" = "$wanterr" ]'

# issue 17's evaluation and printing rules, through a pipe
cat >"$tmp/eval.in" <<'EOF2'
=1+1
1, 2.5, "x"
{1, 2}, 3
"x\r\ny"
"two\nlines"
sweep.run{}
rows = {columns = {"a", "b"}, {a = 1, b = 2, c = 3}, {a = 10, b = 20, c = 30}}
rows
EOF2
IN=$tmp/eval.in run -q -i
want=$(printf '2\n1\t2.5\t"x"\n{1, 2}\t3\n"x\\r\\ny"\ntwo\nlines\n a   b\n--  --\n 1   2\n10  20\n(2 rows; 2 of 3 columns shown: report.print(_, report.columns(_, true)) shows all)')
expect "cli: =expr; values tab-separated; a \\r shown quoted; rows print as a table" "printed" \
    '[ $rc -eq 0 ] && [ "$out" = "$want" ]'
expect "cli: a usage error of a Lua module names the caller's line, no traceback into the module" "stdin:1:" \
    '[ "$err" = "stdin:1: sweep.run: option '\''speeds'\'' (km/h) is required" ]'

# vrsh(1)'s EXAMPLES: the script run with -i, taken from the page itself,
# leaves its results to look at; -l loads modules under the names shown
sed -n '/^\$ cat run.lua$/,/^\$ vrsh/p' man/vrsh.1 | sed '1d;$d' >"$tmp/run.lua"
printf 'print(type(res), res.axles[2].dlc > 0, #res.axles)\n' >"$tmp/look.in"
(cd "$tmp" && "$VRSH" -q -i run.lua D <look.in >out 2>err); rc=$?
out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
expect "cli: vrsh(1)'s -i example keeps the script's results to look at" "res a result" \
    '[ $rc -eq 0 ] && [ -s "$tmp/run.lua" ] && [ "$out" = "$(printf "userdata\ttrue\t5")" ] && [ -z "$err" ]'
ex=$(grep -A2 '^\$ vrsh \\-l vrsh.paper' man/vrsh.1 | head -1 | sed 's/^\$ vrsh //; s/\\-/-/g')
run $ex -e 'print(type(paper), type(paper.save), type(rep.print))'
expect "cli: vrsh(1)'s -l example loads the modules as globals ($ex)" "table function function" \
    '[ $rc -eq 0 ] && [ "$out" = "$(printf "table\tfunction\tfunction")" ]'

printf 'exit\nquit\nexit = 5\nexit\n' >"$tmp/exit.in"
IN=$tmp/exit.in run -q -i
expect "cli: 'exit' or 'quit' alone says how to leave, unless it is a variable" "hint twice, then 5" \
    '[ $rc -eq 0 ] && [ "$out" = "$(printf "Ctrl-D (or os.exit()) leaves vrsh\nCtrl-D (or os.exit()) leaves vrsh\n5")" ]'

printf 'function f()\n  return 1\n' >"$tmp/unfinished.in"
IN=$tmp/unfinished.in run -q -i
expect "cli: input ending inside a chunk is reported with what is missing" "'end' expected" \
    '[ $rc -eq 0 ] && [ "$err" = "stdin:2: '\''end'\'' expected (to close '\''function'\'' at line 1) near <eof>" ]'

printf 'x = 1\n' >"$tmp/nohist.in"
IN=$tmp/nohist.in run -q -i
expect "cli: no history is written without a terminal" "no file" '[ ! -e "$VRSH_HISTORY" ]'

# Ctrl-C (SIGINT) in a script: the error 'interrupted', exit 1
# (each script says when it runs, so the signal never comes before the handler)
waitmark() { for i in $(seq 1 200); do [ -e "$1" ] && break; sleep 0.05; done; rm -f "$1"; }
MARK=$tmp/m1 "$VRSH" -e 'io.open(os.getenv("MARK"), "w"):close() while true do end' >"$tmp/out" 2>"$tmp/err" </dev/null &
pid=$!
waitmark "$tmp/m1"; sleep 0.1; kill -INT $pid; wait $pid; rc=$?
out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
expect "cli: SIGINT stops a script with 'interrupted', exit 1" "vrsh: interrupted" \
    '[ $rc -eq 1 ] && [[ $err == "vrsh: interrupted"* ]]'
MARK=$tmp/m2 "$VRSH" -e 'io.open(os.getenv("MARK"), "w"):close() pcall(function() while true do end end) print("swallowed")' >"$tmp/out" 2>"$tmp/err" </dev/null &
pid=$!
waitmark "$tmp/m2"; sleep 0.1; kill -INT $pid; wait $pid; rc=$?
out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
expect "cli: pcall in the script does not swallow the interrupt" "not swallowed" \
    '[ $rc -eq 1 ] && [ -z "$out" ] && [[ $err == "vrsh: interrupted"* ]]'
# (Ctrl-C never ends the session and Ctrl-\ does: tested in test_session.sh)

# a long computation in C (a simulation) polls the flag and stops, too
if "$VRSH" -q -e 'simulate(truck.new(), road.flat{length = 200}, {speed = 10, record = false})' >/dev/null 2>&1; then
    # the script says when simulate() is about to run; the signal comes after
    MARK=$tmp/started "$VRSH" -q -e 't, r = truck.new(), road.flat{length = 2e5}
        io.open(os.getenv("MARK"), "w"):close()
        simulate(t, r, {speed = 10, record = false}) print("finished")' \
        >"$tmp/out" 2>"$tmp/err" </dev/null &
    pid=$!
    for i in $(seq 1 200); do [ -e "$tmp/started" ] && break; sleep 0.05; done
    sleep 0.3; kill -INT $pid; wait $pid; rc=$?
    out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
    expect "cli: SIGINT stops a simulation running in C" "interrupted" \
        '[ $rc -eq 1 ] && [ -z "$out" ] && [[ $err == *"interrupted"* ]] && [[ $err == *"in function '\''simulate'\''"* ]]'
fi

# make without the packages names 'make deps' instead of failing on lua.h
if command -v make >/dev/null 2>&1 && command -v pkg-config >/dev/null 2>&1; then
    mout=$(PKG_CONFIG_LIBDIR=/nonexistent make --no-print-directory B="$tmp/build" vrsh 2>&1); rc=$?
    out=$mout; err=
    expect "cli: make without the packages says to run 'make deps'" "the message" \
        '[ $rc -ne 0 ] && [[ $mout == *"'\''make deps'\'' installs them"* ]] && [[ $mout != *"lua.h"* ]] && [ ! -e "$tmp/build/main.o" ]'
fi
