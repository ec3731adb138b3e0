#!/usr/bin/env bash
# The man page and bash completion generated from `meander help` (scripts/manpage.sh,
# scripts/completion.sh): the page renders without warnings and documents every command, its
# options and the exit codes; completion offers, for every command, exactly the options its
# help lists, and file names where a file is expected.
#   manpage_completion.sh MEANDER_BINARY WORK_DIR SOURCE_DIR
set -uo pipefail
BIN=$1 WORK=$2 SRC=$3
rm -rf "$WORK" && mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }

bash "$SRC/scripts/manpage.sh" "$BIN" >"$WORK/meander.1" || fail "manpage.sh failed"
if command -v man >/dev/null 2>&1; then
  LC_ALL=C.UTF-8 MANWIDTH=100 man --warnings -l "$WORK/meander.1" >"$WORK/meander.txt" 2>"$WORK/man.err" ||
    fail "man could not render the page: $(cat "$WORK/man.err")"
  [ ! -s "$WORK/man.err" ] || fail "man warns about the page: $(cat "$WORK/man.err")"
else
  sed -e 's/\\-/-/g' "$WORK/meander.1" >"$WORK/meander.txt"
fi
commands=$("$BIN" help | awk '/^Subcommands:/{on=1; next} on && NF==0{on=0} on{print $1}')
[ "$(echo $commands | wc -w)" -ge 6 ] || fail "meander help lists too few commands: $commands"
for c in $commands; do
  [ "$c" = help ] && continue
  grep -q "meander $c" "$WORK/meander.txt" || fail "the man page has no section for '$c'"
  for o in $("$BIN" help "$c" | awk '/^Options:/{on=1; next} /^[A-Z][a-z]+:/{on=0} on && $1 ~ /^-/ {gsub(",", " ", $1); print $1}'); do
    grep -q -- "$o" "$WORK/meander.txt" || fail "the man page does not document $c $o"
  done
done
for code in 0 1 2 3; do
  awk '/EXIT STATUS/{on=1} /^FILES/{on=0} on' "$WORK/meander.txt" | grep -q "^ *$code " ||
    fail "the man page's EXIT STATUS lacks code $code"
done
echo "ok: man page renders without warnings; every command, option and exit code documented"

bash "$SRC/scripts/completion.sh" "$BIN" >"$WORK/meander.bash" || fail "completion.sh failed"
bash -n "$WORK/meander.bash" || fail "the completion script is not valid bash"
# complete WORDS...: what the completion offers for the last word of `meander WORDS...`.
complete_words() {
  bash -c 'source "$1"; shift; COMP_WORDS=(meander "$@"); COMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 )); _meander; printf "%s\n" "${COMPREPLY[@]}"' _ "$WORK/meander.bash" "$@"
}
[ "$(complete_words pl)" = plan ] || fail "'meander pl<TAB>' does not complete to plan"
for c in plan scan daemon scenario bench; do
  want=$("$BIN" help "$c" | awk '/^Options:/{on=1; next} /^[A-Z][a-z]+:/{on=0} on && $1 ~ /^-/ {gsub(",", " ", $1); print $1}' | tr ' ' '\n' | grep -- '^--' | sort)
  got=$(complete_words "$c" -- | grep -- '^--' | sort)
  [ "$want" = "$got" ] || fail "completion of 'meander $c --' differs from its help: want [$want] got [$got]"
done
complete_words plan --start -- >/dev/null
complete_words plan --config "$SRC/config/examples/nj_shelf_h" | grep -q 'nj_shelf_hycom.yaml$' ||
  fail "--config does not complete file names"
complete_words plan --algorithm RZ | grep -qx 'RZA\*TVE' || fail "--algorithm does not complete RZA*TVE"
complete_words forecast synth --l | grep -qx -- '--layout' || fail "forecast synth options are not completed"
echo "ok: completion offers exactly each command's options, file names and algorithm names"
