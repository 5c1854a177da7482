#!/usr/bin/env bash
# test_install.sh — make install DESTDIR=... PREFIX=/usr puts the program, the
# man pages and the Lua modules in place; the installed vrsh works from any
# directory (its modules and manual are inside it); make uninstall removes
# exactly what was installed.
cd "$(dirname "$0")/.." || exit 2
top=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root=$tmp/root
pass() { echo "PASS install: $1"; }
fail() { echo "FAIL install: $1: $2"; }

mkdir -p "$root/usr/bin"
echo keep >"$root/usr/bin/other-program"          # not ours: must survive uninstall
# -o vrsh: install the binary that was built; never rebuild it under running tests
if make -s --no-print-directory -o vrsh install DESTDIR="$root" PREFIX=/usr >"$tmp/log" 2>&1; then
    pass "make install DESTDIR=... PREFIX=/usr succeeds"
else
    fail "make install DESTDIR=... PREFIX=/usr succeeds" "$(tail -n 5 "$tmp/log")"
fi
missing=
for f in usr/bin/vrsh usr/share/man/man1/vrsh.1 usr/share/man/man7/vrsh-lua.7 usr/share/vrsh/lua/init.lua usr/share/vrsh/lua/help.lua \
         usr/share/vrsh/scenarios/paper.lua usr/share/vrsh/scenarios/figures.lua; do
    [ -f "$root/$f" ] || missing="$missing $f"
done
[ -z "$missing" ] && pass "the binary, both man pages, the Lua modules and the scenarios are installed" \
    || fail "the binary, both man pages, the Lua modules and the scenarios are installed" "missing:$missing"
[ -x "$root/usr/bin/vrsh" ] && pass "the binary is executable" || fail "the binary is executable" "mode $(stat -c %a "$root/usr/bin/vrsh" 2>&1)"
for m in man1/vrsh.1 man7/vrsh-lua.7; do
    if command -v groff >/dev/null; then
        w=$(groff -man -ww -z "$root/usr/share/man/$m" 2>&1)
        [ -z "$w" ] && pass "installed $m renders without warnings" || fail "installed $m renders without warnings" "$w"
    fi
done

# run the installed program from elsewhere, with no source tree in sight
mkdir -p "$tmp/elsewhere"
out=$(cd "$tmp/elsewhere" && HOME=$tmp VRSH_HISTORY= "$root/usr/bin/vrsh" -q -e '
  local h = require("vrsh.help")
  local t = assert(h.text("pp"))
  print(type(truck), type(road), t:match("^pp%(%.%.%.%)") ~= nil, #vrsh.embedded("man/vrsh-lua.7") > 100)' 2>&1)
[ "$out" = "$(printf 'table\ttable\ttrue\ttrue')" ] && pass "the installed vrsh runs from another directory with its modules and manual" \
    || fail "the installed vrsh runs from another directory with its modules and manual" "$out"
printf 'print(6 * 7)\n' >"$tmp/elsewhere/s.lua"
out=$(cd "$tmp/elsewhere" && "$root/usr/bin/vrsh" s.lua 2>&1)
[ "$out" = 42 ] && pass "the installed vrsh runs a script in the current directory" || fail "the installed vrsh runs a script" "$out"
# an installed scenario finds the figure code beside it (scenarios/figures.lua), from any directory
out=$(cd "$tmp/elsewhere" && "$root/usr/bin/vrsh" -q "$root/usr/share/vrsh/scenarios/fig5.lua" out --quick 2>&1)
[ -s "$tmp/elsewhere/out/fig5.csv" ] && [ -s "$tmp/elsewhere/out/fig5_forces.csv" ] \
    && pass "an installed paper scenario runs from another directory" \
    || fail "an installed paper scenario runs from another directory" "$(printf '%s' "$out" | tail -n 5)"
if cmp -s "$root/usr/share/man/man1/vrsh.1" "$top/man/vrsh.1" && cmp -s "$root/usr/share/vrsh/lua/init.lua" "$top/lua/init.lua"; then
    pass "installed files are the sources' copies"
else fail "installed files are the sources' copies" "differ"; fi

if make -s --no-print-directory -o vrsh uninstall DESTDIR="$root" PREFIX=/usr >"$tmp/log" 2>&1; then
    pass "make uninstall succeeds"
else fail "make uninstall succeeds" "$(tail -n 5 "$tmp/log")"; fi
left=$(cd "$root" && find . -type f ! -path ./usr/bin/other-program | sort)
[ -z "$left" ] && pass "make uninstall leaves none of vrsh's files" || fail "make uninstall leaves none of vrsh's files" "$left"
[ -f "$root/usr/bin/other-program" ] && pass "make uninstall leaves other files alone" || fail "make uninstall leaves other files alone" "other-program removed"
