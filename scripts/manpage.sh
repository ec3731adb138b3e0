#!/usr/bin/env bash
# Writes the meander(1) man page from the program's own help, so the two cannot drift:
#   scripts/manpage.sh MEANDER_BINARY > meander.1
# Sections: NAME, SYNOPSIS, DESCRIPTION and the exit codes from `meander help`, then one
# section per command from `meander help COMMAND`, then FILES and SEE ALSO.
set -euo pipefail
bin=${1:?usage: scripts/manpage.sh MEANDER_BINARY}
version=$("$bin" --version | awk '{print $2}')

# troff-safe text: backslashes doubled, a leading . or ' escaped, hyphens as \-.
esc() { sed -e 's/\\/\\\\/g' -e 's/^\([.'"'"']\)/\\\&\1/' -e 's/-/\\-/g'; }

top=$("$bin" help)
commands=$(printf '%s\n' "$top" | awk '/^Subcommands:/{on=1; next} on && NF==0{on=0} on{print $1}')
[ -n "$commands" ] || { echo "manpage: no commands in '$bin help'" >&2; exit 1; }

cat <<HEAD
.TH MEANDER 1 "" "meander $version" "User Commands"
.SH NAME
meander \- robust time\-optimal route planning for underwater gliders through time\-varying, uncertain ocean currents
.SH SYNOPSIS
.B meander
.I command
.RI [ options ]
.br
.B meander help
.RI [ command ]
.SH DESCRIPTION
Meander plans time\-optimal and robust glider routes (the TVE family of Eichhorn & Kremer)
through gridded ocean forecasts or analytic fields: one plan, a departure\-time scan, a scripted
scenario, or an onboard daemon that replans on every forecast and position fix.
A geographic mission (field kind forecast) reads and writes UTC times and lon/lat positions.
.SH COMMANDS
HEAD
for c in $commands; do
  [ "$c" = help ] && continue
  summary=$(printf '%s\n' "$top" | awk -v c="$c" '/^Subcommands:/{on=1; next} on && $1==c {sub(/^ *[^ ]+ +/, ""); print; exit}')
  printf '.SS "meander %s"\n' "$c"
  printf '%s\n' "$summary" | esc
  printf '.PP\n.nf\n'
  "$bin" help "$c" | sed -n '/^Usage:/,/^Exit codes:/p' | sed '/^Exit codes:/d' | cat -s | esc
  # sub-commands of a command (forecast synth)
  subs=$("$bin" help "$c" | awk '/^Subcommands:/{on=1; next} on && NF==0{on=0} on{print $1}')
  printf '.fi\n'
  for s in $subs; do
    printf '.PP\n.B meander %s %s\n.nf\n' "$c" "$s"
    "$bin" "$c" "$s" --help | sed -e 's|^Usage: [^ ]*meander |Usage: meander |' | sed -n '/^Usage:/,/^Exit codes:/p' | sed '/^Exit codes:/d' | cat -s | esc
    printf '.fi\n'
  done
done
echo '.SH EXIT STATUS'
printf '%s\n' "$top" | sed -n '/^Exit codes:/,/^$/p' | sed '1d;/^$/d' | sed 's/^ *\([0-9]\) *\(.*\)$/.TP\n.B \1\n\2/' | esc | sed 's/^\\&\././; s/^\.TP$/.TP/'
cat <<'TAIL'
.SH FILES
.TP
.I route.json, route.csv, plot.svg
the plan, its waypoints (lon, lat, UTC, dive band) and its map, in the output folder
.TP
.I route.geojson, route.gpx, route.kml, goto_lNN.ma, moos_points.txt
GIS and vehicle files of a geographic mission
.TP
.I status.json
the daemon's state, rewritten atomically
.SH SEE ALSO
The documentation in docs/ of the source tree: config.md (every key), daemon.md, scenarios.md,
gis.md, forecasts.md.
TAIL
