#!/usr/bin/env bash
# A run's time series and hazard maps open in ParaView (pvbatch), and the first arrival grows
# downslope (tests/cli/hazard_maps_check.py); tools/render draws it in ParaView; the loads and
# maps are the same bytes for 1 and 2 threads. Usage: test_hazard_maps.sh GRANFV SOURCE_DIR
set -u
granfv=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$granfv" run "$src/tests/data/cap_on_plain_chute.toml" --set time.end=1.2 --out "$work/out" --quiet > "$work/run.log" 2>&1 \
  || { cat "$work/run.log"; exit 1; }
"$src/tools/pvbatch" --no-display "$src/tests/cli/hazard_maps_check.py" "$work/out/cap_on_plain_chute.pvd" "$work/out/cap_on_plain_chute_maps.vtu" || exit 1
# and tools/render draws the run (pvbatch on its own Xvfb: tools/pvbatch)
"$src/tools/render" "$work/out/cap_on_plain_chute.pvd" --times 1.0 --out "$work/render" > "$work/render.log" 2>&1 \
  || { echo "FAIL tools/render: $(cat "$work/render.log")"; exit 1; }
size=$(stat -c %s "$work/render/frame_0000.png" 2> /dev/null || echo 0)
[ "$size" -gt 20000 ] || { echo "FAIL tools/render wrote $size bytes"; exit 1; }
echo "tools/render: $size bytes"
# the loads and the maps are the same bytes for 1 and 2 threads (the default scene, to 0.3 s)
for t in 1 2; do
  "$granfv" run "$src/scenes/chute_dam_dry.toml" --threads $t --set time.end=0.3 --set "time.output_times=[0.13]" \
    --set mesh.parameters.size_far=0.03 --out "$work/t$t" --quiet > "$work/t$t.log" 2>&1 || { cat "$work/t$t.log"; exit 1; }
done
for f in chute_dam_dry_loads.csv chute_dam_dry_obstacles.csv chute_dam_dry_maps.vtu; do
  cmp -s "$work/t1/$f" "$work/t2/$f" || { echo "FAIL $f differs between 1 and 2 threads"; exit 1; }
done
echo "loads and maps: the same bytes for 1 and 2 threads"
