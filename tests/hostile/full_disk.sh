#!/usr/bin/env bash
# A disk that fills mid-run: a run writes into a small tmpfs until it is full. It must exit 3 and
# say what it could not write; every output left is complete (VTK opens it, the .pvd lists only
# files that exist, CSVs end in whole rows), the checkpoint restarts once there is room, and the
# restarted run finishes. Needs root to mount the tmpfs: skipped (exit 77) where mounting fails.
# Usage: full_disk.sh GRANFV SOURCE_DIR
set -u
granfv=$1
src=$2
work=$(mktemp -d)
disk="$work/disk"
mkdir -p "$disk"
cleanup() {
  mountpoint -q "$disk" && umount "$disk"
  rm -rf "$work"
}
trap cleanup EXIT
if ! mount -t tmpfs -o size=1200k tmpfs "$disk" 2> "$work/mount.log"; then
  echo "SKIP: cannot mount a tmpfs here (needs root and mount rights): $(cat "$work/mount.log")"
  exit 77
fi
sed -e "s|../../geo/|$src/geo/|" -e 's/^end = 3.0/end = 0.6/' -e 's/^output_interval = 0.5/output_interval = 0.02/' \
  "$src/tests/data/cap_on_plain_chute.toml" > "$work/scene.toml"
failed=0
passed=0
ok() { passed=$((passed + 1)); }
no() { failed=$((failed + 1)); echo "FAIL $*"; }

"$granfv" run "$work/scene.toml" --out "$disk/out" --quiet > "$work/full.log" 2>&1
code=$?
[ "$code" -eq 3 ] && ok || no "full disk: exit $code, expected 3: $(cat "$work/full.log")"
grep -q "cannot write" "$work/full.log" && ok || no "full disk: no message naming the write: $(cat "$work/full.log")"
grep -q "No space left on device\|full disk" "$work/full.log" && ok || no "full disk: the cause is not named: $(cat "$work/full.log")"
n=$(ls "$disk/out"/cap_on_plain_chute_0*.vtu 2> /dev/null | wc -l)
[ "$n" -ge 2 ] && ok || no "full disk: only $n outputs before the disk filled (the test's disk is too small)"
ls "$disk/out"/*.part > /dev/null 2>&1 && no "full disk: temporaries left: $(ls "$disk/out")" || ok
/usr/bin/python3 "$src/tests/cli/read_outputs.py" "$disk/out" > "$work/read.log" 2>&1 && ok \
  || no "full disk: incomplete outputs: $(cat "$work/read.log")"
[ -f "$disk/out/cap_on_plain_chute.ckpt" ] && ok || no "full disk: no checkpoint"

# room again: the checkpoint continues the run to its end
mount -o remount,size=64m "$disk"
"$granfv" run "$work/scene.toml" --out "$disk/out" --quiet --restart "$disk/out/cap_on_plain_chute.ckpt" \
  > "$work/restart.log" 2>&1
code=$?
[ "$code" -eq 0 ] && ok || no "restart after the full disk: exit $code: $(cat "$work/restart.log")"
grep -q "wrote 31 VTU files" "$work/restart.log" && ok || no "restart after the full disk: $(cat "$work/restart.log")"
/usr/bin/python3 "$src/tests/cli/read_outputs.py" "$disk/out" > "$work/read.log" 2>&1 && ok \
  || no "after the restart: incomplete outputs: $(cat "$work/read.log")"
rows=$(tail -n +2 "$disk/out/cap_on_plain_chute_diagnostics.csv" | cut -d, -f1 | sort -g | uniq -d | wc -l)
[ "$rows" -eq 0 ] && ok || no "after the restart: $rows diagnostics rows twice"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
