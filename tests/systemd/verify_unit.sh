#!/bin/sh
# systemd-analyze verify on config/systemd/meander-daemon@.service (docs/daemon.md, "Running
# under systemd"). Usage: verify_unit.sh <unit file> <meander binary>.
# Exit 77 (CTest SKIP_RETURN_CODE) when systemd-analyze is not installed (Debian: systemd).
# Any message from verify is a failure, warnings included. The unit's ExecStart/ExecReload
# binary, /usr/local/bin/meander, is pointed at the built one (verify checks it is executable).
set -u
unit=$1
meander=$2
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "SKIP: systemd-analyze not installed (apt-get install systemd)"
  exit 77
fi
dir=$(mktemp -d "${TMPDIR:-/tmp}/meander-unit.XXXXXX") || exit 1
trap 'rm -rf "$dir"' EXIT
fail=0

# verify prints nothing and exits 0 for a clean unit.
check() {  # <unit path> <what>
  out=$(systemd-analyze verify "$1" 2>&1)
  rc=$?
  if [ "$rc" -ne 0 ] || [ -n "$out" ]; then
    echo "FAIL: systemd-analyze verify $2 (exit $rc):"
    echo "$out"
    fail=1
  else
    echo "ok: systemd-analyze verify $2: clean"
  fi
}

sed "s|/usr/local/bin/meander|$meander|g" "$unit" >"$dir/meander-daemon@.service"
check "$dir/meander-daemon@.service" "the template"
# An instance as `systemctl enable` names it: the escaped mission folder.
cp "$dir/meander-daemon@.service" "$dir/meander-daemon@srv-meander-nj_shelf.service"
check "$dir/meander-daemon@srv-meander-nj_shelf.service" "the instance srv-meander-nj_shelf"

# The check is not vacuous: verify does report a misspelt key and a bad Restart= value here.
sed 's/^Restart=on-failure$/Restart=on-falure/; s/^ProtectSystem=strict$/ProtectSystm=strict/' \
  "$dir/meander-daemon@.service" >"$dir/broken@.service"
out=$(systemd-analyze verify "$dir/broken@.service" 2>&1)
case $out in
  *"Unknown key 'ProtectSystm'"*"on-falure"* | *"on-falure"*"Unknown key 'ProtectSystm'"*)
    echo "ok: verify reports a broken copy" ;;
  *) echo "FAIL: verify did not report the broken copy:"; echo "$out"; fail=1 ;;
esac

# What the daemon's exit codes and signals need (apps/daemon_command.cpp, docs/daemon.md).
for line in 'Restart=on-failure' 'RestartPreventExitStatus=2' 'ExecReload=/bin/kill -HUP $MAINPID' \
            'ProtectSystem=strict' 'ReadWritePaths=%f' 'NoNewPrivileges=yes'; do
  if grep -qxF "$line" "$unit"; then echo "ok: $line"; else echo "FAIL: missing $line"; fail=1; fi
done
exit $fail
