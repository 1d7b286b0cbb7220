#!/usr/bin/env bash
# The default demo (chute_dam_dry, shipped mesh, to 1.5 s) with the active set, frozen films and
# all, ends in the same bytes as with every cell computed: the final checkpoint (state, peaks,
# step count) and the last VTU file. Usage: test_active_set_demo.sh GRANFV SOURCE_DIR
set -u
granfv=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$granfv" run "$src/scenes/chute_dam_dry.toml" --threads 2 --quiet --out "$work/active" > "$work/active.log" 2>&1 || { cat "$work/active.log"; exit 1; }
"$granfv" run "$src/scenes/chute_dam_dry.toml" --threads 2 --quiet --out "$work/all" --all-cells > "$work/all.log" 2>&1 || { cat "$work/all.log"; exit 1; }
grep "active set:" "$work/active.log"
status=0
for f in chute_dam_dry.ckpt chute_dam_dry_0051.vtu; do
  if cmp "$work/active/$f" "$work/all/$f"; then echo "same bytes: $f"; else status=1; fi
done
exit $status
