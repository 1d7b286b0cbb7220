#!/usr/bin/env bash
# Distributed runs give the serial run's bits (docs/distributed.md): chute_dam_dry and
# chute_wedge_wet, shortened and coarsened, on 1, 2, 3 and 4 ranks (oversubscribed on this
# 2-core machine) against the plain run: the final checkpoint, the maps, the diagnostics, loads
# and summaries byte for byte, and the last output: on 2 ranks gathered (--gather-output) the
# same bytes, on 3 and 4 its .pvtu's pieces the same cells and fields (pieces_check.py); the
# .pvd of pieces opens in ParaView. The flume's probes on 3 ranks are the serial run's.
# A terrain scene (avaKot at 20 m) on 2 and 3 ranks to its kinetic-energy stop: the serial bits.
# They repartition as the flow moves; the static partition and 2 ranks of 2 OpenMP threads give
# the serial bits too; a 3-rank checkpoint continues on 2 ranks to the serial run's bits. A run
# that breaks down ends every rank with exit 3 and one diagnosis, the serial one; SIGTERM to the
# ranks gives a checkpoint and exit 130, and to mpirun a checkpoint; SIGUSR1 to mpirun a checkpoint
# and exit 130. A repartitioning run's first
# partition shares the release between the ranks. A rank stopped for seconds holds the others and
# the run still ends with the serial bits.
# Usage: test_mpi.sh GRANFV SOURCE_DIR
set -u
granfv=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun=(mpirun --oversubscribe -x OMP_NUM_THREADS=1)
[ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)
failed=0
passed=0
ok() { passed=$((passed + 1)); }
no() { failed=$((failed + 1)); echo "FAIL $*"; }
shorter=(--set mesh.parameters.size_far=0.024 --set time.output_interval=0.05)
coarse=(--threads 1 "${shorter[@]}")

same_run() {  # NAME DIR_A DIR_B: B's last output A's last VTU (the same bytes, or as pieces the
  # same cells and fields) and the final checkpoints the same bytes (but for the outputs' names
  # where B wrote pieces: same_checkpoint.py)
  local last
  last=$(ls "$2/$1"_0*.vtu | tail -1)
  if [ -e "$3/$(basename "$last" .vtu).pvtu" ]; then
    /usr/bin/python3 "$src/tests/mpi/pieces_check.py" "$last" "$3/$(basename "$last" .vtu).pvtu" > /dev/null &&
      /usr/bin/python3 "$src/tests/mpi/same_checkpoint.py" "$2/$1.ckpt" "$3/$1.ckpt" > /dev/null
  else
    cmp -s "$last" "$3/$(basename "$last")" && cmp -s "$2/$1.ckpt" "$3/$1.ckpt"
  fi
}

for scene in chute_dam_dry:0.3 chute_wedge_wet:0.15; do
  name=${scene%%:*}
  end=${scene##*:}
  args=("$src/scenes/$name.toml" --quiet "${coarse[@]}" --set time.end="$end" --set "time.output_times=[$end]")
  "$granfv" run "${args[@]}" --out "$work/$name.serial" > "$work/$name.serial.log" 2>&1 || no "$name serial: $(cat "$work/$name.serial.log")"
  for n in 1 2 3 4; do
    gathered=()
    [ $n -eq 2 ] && gathered=(--gather-output)
    "${mpirun[@]}" -n $n "$granfv" run "${args[@]}" "${gathered[@]}" --out "$work/$name.$n" > "$work/$name.$n.log" 2>&1
    code=$?
    if [ $code -eq 0 ] && same_run "$name" "$work/$name.serial" "$work/$name.$n"; then ok; else no "$name on $n ranks (exit $code): not the serial bits: $(tail -3 "$work/$name.$n.log")"; fi
    # the diagnostics (without the wall clock), the obstacles' loads and summaries, the maps
    for f in "$work/$name.serial"/*.csv "$work/$name.serial/${name}_maps.vtu"; do
      b=$(basename "$f")
      if [ "$b" = "${name}_diagnostics.csv" ]; then
        cmp -s <(cut -d, -f1-8 "$f") <(cut -d, -f1-8 "$work/$name.$n/$b") && ok || no "$name on $n ranks: $b differs"
      else
        cmp -s "$f" "$work/$name.$n/$b" && ok || no "$name on $n ranks: $b differs"
      fi
    done
  done
done

# A terrain scene (avaKot at 20 m, to its kinetic-energy stop at 10 % of the peak, which the
# root decides for every rank) on 2 and 3 ranks: the serial run's checkpoint, diagnostics, maps,
# summary and GeoTIFFs, and the same stop
terrain=("$src/scenes/terrain_avakot.toml" --quiet --threads 1 --set terrain.size=20 --set terrain.release_size=10
  --set time.output_interval=50 --set time.kinetic_energy_stop=0.1)
"$granfv" run "${terrain[@]}" --out "$work/terrain.serial" > "$work/terrain.serial.log" 2>&1 || no "terrain serial: $(cat "$work/terrain.serial.log")"
for n in 2 3; do
  "${mpirun[@]}" -n $n "$granfv" run "${terrain[@]}" --out "$work/terrain.$n" > "$work/terrain.$n.log" 2>&1
  code=$?
  [ $code -eq 0 ] && /usr/bin/python3 "$src/tests/mpi/same_checkpoint.py" "$work/terrain.serial/terrain_avakot.ckpt" \
    "$work/terrain.$n/terrain_avakot.ckpt" > /dev/null && ok || no "terrain on $n ranks (exit $code): not the serial bits: $(tail -3 "$work/terrain.$n.log")"
  for f in "$work"/terrain.serial/*.csv "$work"/terrain.serial/*.tif "$work/terrain.serial/terrain_avakot_maps.vtu"; do
    b=$(basename "$f")
    if [ "$b" = terrain_avakot_diagnostics.csv ]; then
      cmp -s <(cut -d, -f1-8 "$f") <(cut -d, -f1-8 "$work/terrain.$n/$b") && ok || no "terrain on $n ranks: $b differs"
    else
      cmp -s "$f" "$work/terrain.$n/$b" && ok || no "terrain on $n ranks: $b differs"
    fi
  done
  [ "$(grep stopped "$work/terrain.serial.log")" = "$(grep stopped "$work/terrain.$n.log")" ] && grep -q stopped "$work/terrain.$n.log" &&
    ok || no "terrain on $n ranks: not the serial run's stop"
done

# the outputs' forms: gathered on 2 ranks, pieces on 3 (one per rank), and the .pvd of pieces
# opens in ParaView (pvbatch): every output with every cell
[ ! -e "$work/chute_dam_dry.2/chute_dam_dry_0000.pvtu" ] && [ -e "$work/chute_dam_dry.2/chute_dam_dry_0000.vtu" ] && ok ||
  no "2 ranks with --gather-output wrote pieces"
[ "$(ls "$work"/chute_dam_dry.3/chute_dam_dry_0000_p*.vtu | wc -l)" -eq 3 ] && [ ! -e "$work/chute_dam_dry.3/chute_dam_dry_0000.vtu" ] &&
  ok || no "3 ranks: not 3 pieces per output"
cat > "$work/open.py" <<'PY'
import sys
from paraview import simple as pv
series = pv.PVDReader(FileName=sys.argv[1])
counts = set()
for t in series.TimestepValues:
    series.UpdatePipeline(t)
    counts.add(series.GetDataInformation().GetNumberOfCells())
print(len(series.TimestepValues), "outputs of", counts, "cells")
sys.exit(0 if counts == {int(sys.argv[2])} else 1)
PY
cells=$(grep -a -o 'NumberOfCells="[0-9]*"' "$work/chute_dam_dry.serial/chute_dam_dry_0000.vtu" | grep -o '[0-9]*')
"$src/tools/pvbatch" --no-display "$work/open.py" "$work/chute_dam_dry.3/chute_dam_dry.pvd" "$cells" > "$work/open.log" 2>&1 && ok ||
  no "ParaView does not open the pieces' .pvd with $cells cells each: $(tail -3 "$work/open.log")"

# the static partition (the others repartition by the active cells as the flow moves)
"${mpirun[@]}" -n 3 "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --repartition 0 \
  --set time.end=0.3 --set "time.output_times=[0.3]" --out "$work/static" > "$work/static.log" 2>&1
code=$?
if [ $code -eq 0 ] && same_run chute_dam_dry "$work/chute_dam_dry.serial" "$work/static" &&
  grep -q "partitioned again 0 times" "$work/static.log"; then ok; else no "3 ranks, static (exit $code): $(tail -3 "$work/static.log")"; fi
grep -q "partitioned again [1-9]" "$work/chute_dam_dry.3.log" && ok || no "3 ranks never repartitioned: $(tail -3 "$work/chute_dam_dry.3.log")"

# the first partition: repartitioning, it weighs the starting material (the release shared by
# both ranks before any repartition); static, the cells (the release on one rank)
for x in 1.1 0; do
  "${mpirun[@]}" -n 2 "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --repartition $x \
    --set time.end=0.015 --set "time.output_times=[]" --out "$work/first.$x" > "$work/first.$x.log" 2>&1
done
imbalance() { grep -o "partitioned again 0 times .* load imbalance [0-9.]*" "$1" | grep -o "[0-9.]*$"; }
first=$(imbalance "$work/first.1.1.log")
static=$(imbalance "$work/first.0.log")
[ -n "$first" ] && [ -n "$static" ] && awk -v a="$first" -v b="$static" 'BEGIN { exit !(a < 1.2 && b > 1.5) }' && ok ||
  no "the first partition: imbalance ${first:-?} (material weights, expected < 1.2) and ${static:-?} (static, expected > 1.5)"

# OpenMP threads inside the ranks: 2 ranks of 2 threads (passive waiting: 4 threads on 2 cores)
"${mpirun[@]}" -n 2 -x OMP_NUM_THREADS=2 -x OMP_WAIT_POLICY=passive "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet \
  "${shorter[@]}" --threads 2 --set time.end=0.3 --set "time.output_times=[0.3]" --out "$work/threads" > "$work/threads.log" 2>&1
code=$?
if [ $code -eq 0 ] && same_run chute_dam_dry "$work/chute_dam_dry.serial" "$work/threads"; then ok; else no "2 ranks of 2 threads (exit $code): not the serial bits: $(tail -3 "$work/threads.log")"; fi

# a rank much slower than the others: one of 3 stopped (SIGSTOP) for 3 s once the run steps, then
# let go; the others wait for it, and the run ends with the serial bits
"${mpirun[@]}" -n 3 "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --set time.end=0.3 \
  --set "time.output_times=[0.3]" --out "$work/slow" > "$work/slow.log" 2>&1 &
mpid=$!
for _ in $(seq 600); do
  [ "$(cat "$work/slow/chute_dam_dry_diagnostics.csv" 2> /dev/null | wc -l)" -ge 5 ] && break
  sleep 0.1
done
rank=$(pgrep -P $mpid | tail -1)
kill -STOP "$rank"
sleep 3
steps_stopped=$(cat "$work/slow/chute_dam_dry_diagnostics.csv" | wc -l)
sleep 1
[ "$(cat "$work/slow/chute_dam_dry_diagnostics.csv" | wc -l)" -eq "$steps_stopped" ] && ok ||
  no "a stopped rank: the others stepped on without it"
kill -CONT "$rank"
wait $mpid
code=$?
if [ $code -eq 0 ] && same_run chute_dam_dry "$work/chute_dam_dry.serial" "$work/slow"; then ok; else no "a slow rank (exit $code): not the serial bits: $(tail -3 "$work/slow.log")"; fi

# fully wet, with outflow (the outflow's sum over the ranks' edges): a dam break onto a layer
sed -e "s|../../geo/|$src/geo/|" -e 's/^depth_right = 0.0/depth_right = 0.02/' -e 's/^end = 0.8/end = 0.4/' \
  "$src/scenes/stress/dam_break_dry.toml" > "$work/wet.toml"
args=("$work/wet.toml" --quiet --threads 1 --set mesh.parameters.size_far=0.02)
"$granfv" run "${args[@]}" --out "$work/wet.serial" > "$work/wet.serial.log" 2>&1 || no "wet serial: $(cat "$work/wet.serial.log")"
grep -q "outflow 0 of" "$work/wet.serial.log" && no "wet: no outflow: $(cat "$work/wet.serial.log")"
for n in 2 3; do
  "${mpirun[@]}" -n $n "$granfv" run "${args[@]}" --out "$work/wet.$n" > "$work/wet.$n.log" 2>&1
  code=$?
  if [ $code -eq 0 ] && same_run stress_dam_break_dry "$work/wet.serial" "$work/wet.$n"; then ok; else no "wet dam break on $n ranks (exit $code): not the serial bits: $(tail -3 "$work/wet.$n.log")"; fi
done

# the mixture with probes (written by the root from their cells' owners): the flume to 1 s on 3
# ranks, its probes, diagnostics and checkpoint the serial run's
args=("$src/scenes/usgs_flume.toml" --quiet --threads 1 --set time.end=1.0)
"$granfv" run "${args[@]}" --out "$work/flume.serial" > "$work/flume.serial.log" 2>&1 || no "flume serial: $(cat "$work/flume.serial.log")"
"${mpirun[@]}" -n 3 "$granfv" run "${args[@]}" --out "$work/flume.3" > "$work/flume.3.log" 2>&1
code=$?
[ "$(wc -l < "$work/flume.serial/usgs_flume_probes.csv")" -gt 100 ] && [ $code -eq 0 ] &&
  cmp -s "$work/flume.serial/usgs_flume_probes.csv" "$work/flume.3/usgs_flume_probes.csv" &&
  cmp -s <(cut -d, -f1-8 "$work/flume.serial/usgs_flume_diagnostics.csv") <(cut -d, -f1-8 "$work/flume.3/usgs_flume_diagnostics.csv") &&
  /usr/bin/python3 "$src/tests/mpi/same_checkpoint.py" "$work/flume.serial/usgs_flume.ckpt" "$work/flume.3/usgs_flume.ckpt" > /dev/null &&
  ok || no "flume on 3 ranks (exit $code): probes, diagnostics or checkpoint not the serial run's: $(tail -3 "$work/flume.3.log")"

# a 3-rank checkpoint at t = 0.15 continued on 2 ranks to 0.3: the serial run's 0.3
args=("$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --set "time.output_times=[0.15]")
"$granfv" run "${args[@]}" --set time.end=0.3 --out "$work/restart.serial" > "$work/restart.serial.log" 2>&1 || no "serial to 0.3: $(cat "$work/restart.serial.log")"
"${mpirun[@]}" -n 3 "$granfv" run "${args[@]}" --set time.end=0.15 --out "$work/restart" > "$work/restart3.log" 2>&1 || no "3 ranks to 0.15: $(tail -3 "$work/restart3.log")"
"${mpirun[@]}" -n 2 "$granfv" run "${args[@]}" --set time.end=0.3 --out "$work/restart" --restart "$work/restart/chute_dam_dry.ckpt" > "$work/restart2.log" 2>&1
code=$?
if [ $code -eq 0 ] && same_run chute_dam_dry "$work/restart.serial" "$work/restart"; then ok; else no "restart of a 3-rank checkpoint on 2 ranks (exit $code): $(tail -3 "$work/restart2.log")"; fi

# one of three ranks killed (SIGKILL) while the root writes a checkpoint (held open by the fault
# injection GRANFV_FAULT_CHECKPOINT_PAUSE, docs/robustness.md): the folder keeps the previous
# complete checkpoint (t = 0.05), and 2 ranks continue from it to the serial run's final bytes
args=("$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --set "time.output_times=[0.15]" --set time.end=0.3
      --set output.checkpoint_interval=1 --gather-output)
"$granfv" run "${args[@]}" --out "$work/kill.serial" > "$work/kill.serial.log" 2>&1 || no "serial, a checkpoint per output: $(cat "$work/kill.serial.log")"
kill_rank() {  # PID RANK: SIGKILL to rank RANK of the mpirun PID
  local r
  for r in $(pgrep -P "$1"); do
    [ "$(tr '\0' '\n' < /proc/$r/environ | sed -n 's/^OMPI_COMM_WORLD_RANK=//p')" = "$2" ] && kill -KILL "$r"
  done
}
resumes_to_serial() {  # DIR FAULT: 2 ranks continue from DIR's checkpoint to the serial run's final bytes
  "${mpirun[@]}" -n 2 "$granfv" run "${args[@]}" --out "$1" --restart "$1/chute_dam_dry.ckpt" > "$1.resume.log" 2>&1
  local code=$?
  [ $code -eq 0 ] && cmp -s "$work/kill.serial/chute_dam_dry.ckpt" "$1/chute_dam_dry.ckpt" && ok ||
    no "restart on 2 ranks after $2 (exit $code): not the serial run's final checkpoint: $(tail -3 "$1.resume.log")"
}
GRANFV_FAULT_CHECKPOINT_PAUSE=1 "${mpirun[@]}" -x GRANFV_FAULT_CHECKPOINT_PAUSE -n 3 "$granfv" run "${args[@]}" --out "$work/kill" \
  > "$work/kill3.log" 2>&1 &
pid=$!
for _ in $(seq 600); do  # the first checkpoint complete, the second being written
  [ -f "$work/kill/chute_dam_dry.ckpt" ] && [ -f "$work/kill/chute_dam_dry.ckpt.part" ] && break
  sleep 0.05
done
kill_rank $pid 2
wait $pid
code=$?
kept_time=$(/usr/bin/python3 -c "import struct, sys; print(struct.unpack('<d', open(sys.argv[1], 'rb').read()[40:48])[0])" \
  "$work/kill/chute_dam_dry.ckpt" 2> /dev/null)
[ $code -ne 0 ] && [ "$kept_time" = 0.05 ] && ok || no "SIGKILL of a rank mid-checkpoint: exit $code, kept checkpoint at t = $kept_time"
resumes_to_serial "$work/kill" "a rank's SIGKILL mid-checkpoint"

# one of three ranks killed (SIGKILL) mid-step, once the first checkpoint is written: the folder
# keeps a complete checkpoint and complete outputs, and 2 ranks continue from it to the serial
# run's final bytes
"${mpirun[@]}" -n 3 "$granfv" run "${args[@]}" --out "$work/killstep" > "$work/killstep3.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ -f "$work/killstep/chute_dam_dry.ckpt" ] && [ ! -f "$work/killstep/chute_dam_dry.ckpt.part" ] && break
  sleep 0.05
done
kill_rank $pid 1  # at once: the run is stepping on from 0.05 s to 0.3 s (a wait here let it end first)
wait $pid
code=$?
[ $code -ne 0 ] && ok || no "SIGKILL of a rank mid-step: exit $code"
/usr/bin/python3 "$src/tests/cli/read_outputs.py" "$work/killstep" > "$work/killstep.read" 2>&1 && ok ||
  no "SIGKILL of a rank mid-step: incomplete outputs: $(cat "$work/killstep.read")"
resumes_to_serial "$work/killstep" "a rank's SIGKILL mid-step"

# one of three ranks killed (SIGKILL) while the root writes an output (held as .part by the fault
# injection GRANFV_FAULT_OUTPUT_PAUSE; mpirun then stops the others, the root within its checkpoint
# or its next output): every output left complete, the .pvd lists only them, and 2 ranks continue
# from the last complete checkpoint to the serial run's final bytes
GRANFV_FAULT_OUTPUT_PAUSE=1 "${mpirun[@]}" -x GRANFV_FAULT_OUTPUT_PAUSE -n 3 "$granfv" run "${args[@]}" --out "$work/killout" \
  > "$work/killout3.log" 2>&1 &
pid=$!
for _ in $(seq 600); do  # the third output being written (the checkpoint of the second is complete)
  [ -f "$work/killout/chute_dam_dry_0002.vtu.part" ] && break
  sleep 0.05
done
kill_rank $pid 2
wait $pid
code=$?
[ $code -ne 0 ] && [ -f "$work/killout/chute_dam_dry_0001.vtu" ] && ok ||
  no "SIGKILL of a rank mid-output: exit $code, left $(ls "$work/killout" | tr '\n' ' ')"
/usr/bin/python3 "$src/tests/cli/read_outputs.py" "$work/killout" > "$work/killout.read" 2>&1 && ok ||
  no "SIGKILL of a rank mid-output: incomplete outputs: $(cat "$work/killout.read")"
resumes_to_serial "$work/killout" "a rank's SIGKILL mid-output"

# local time steps run on one rank: refused on two (exit 2, the key named, nothing written)
"${mpirun[@]}" -n 2 "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --set numerics.time_levels=2 \
  --out "$work/lts" > "$work/lts.log" 2>&1
code=$?
[ $code -eq 2 ] && grep -q "numerics.time_levels: local time steps run on one rank" "$work/lts.log" && [ ! -e "$work/lts" ] && ok ||
  no "local time steps on 2 ranks: exit $code, expected 2: $(cat "$work/lts.log")"

# a run that breaks down (a speed limit below the flow's, found by one rank): exit 3 on every
# rank, the serial run's diagnosis once, the serial run's last good state
bad=("$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --set time.end=0.3 --set "time.output_times=[0.15]" --set numerics.max_speed=1.0)
"$granfv" run "${bad[@]}" --out "$work/fail.serial" > "$work/fail.serial.log" 2>&1
"${mpirun[@]}" -n 3 "$granfv" run "${bad[@]}" --out "$work/fail.3" > "$work/fail.3.log" 2>&1
code=$?
[ $code -eq 3 ] && ok || no "breakdown on 3 ranks: exit $code, expected 3"
[ "$(grep -c 'run failed' "$work/fail.3.log")" -eq 1 ] && grep -qF "$(cat "$work/fail.serial.log")" "$work/fail.3.log" && ok ||
  no "breakdown on 3 ranks: not the serial diagnosis once: $(cat "$work/fail.3.log")"
/usr/bin/python3 "$src/tests/mpi/same_checkpoint.py" "$work/fail.serial/chute_dam_dry.ckpt" "$work/fail.3/chute_dam_dry.ckpt" > /dev/null &&
  cmp -s "$work/fail.serial/chute_dam_dry_last_good.vtu" "$work/fail.3/chute_dam_dry_last_good.vtu" && ok ||
  no "breakdown on 3 ranks: not the serial last good state"

stepping_run() {  # DIR: a 2-rank run writing there, in the background (pid), once it has taken 20 steps
  # (repartitioning as it goes: a stop signal in a METIS call is test_partition.cpp's)
  "${mpirun[@]}" -n 2 "$granfv" run "$src/scenes/chute_dam_dry.toml" --quiet "${coarse[@]}" --out "$1" > "$1.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    [ "$(cat "$1/chute_dam_dry_diagnostics.csv" 2> /dev/null | wc -l)" -ge 20 ] && break
    sleep 0.1
  done
}

stopped_run() {  # NAME DIR SIGNAL TARGET EXPECTED: a 2-rank run in DIR sent SIGNAL (TARGET ranks:
  # the ranks, mpirun: mpirun itself) once it steps; a checkpoint, the restart hint and the exit
  # code EXPECTED (nonzero: any but 0)
  stepping_run "$2"
  if [ "$4" = ranks ]; then pkill -"$3" -P $pid; else kill -"$3" $pid; fi
  wait $pid
  local code=$?
  { [ "$5" = nonzero ] && [ $code -ne 0 ] || [ "$5" = "$code" ]; } && [ -f "$2/chute_dam_dry.ckpt" ] &&
    grep -q "continue with --restart" "$2.log" && ok || no "$1: exit $code, expected $5: $(cat "$2.log")"
}
# SIGTERM to the ranks (as a batch system's cancel sends it to every task): a checkpoint, exit 130
stopped_run "SIGTERM on 2 ranks" "$work/term" TERM ranks 130
# SIGTERM to mpirun itself: forwarded, the same checkpoint (mpirun returns its own code, 1)
stopped_run "SIGTERM to mpirun" "$work/term2" TERM mpirun nonzero
# SIGUSR1 to mpirun (which forwards it to the ranks, as Slurm's --signal=USR1@T sends it to every
# task before the time limit): the checkpoint, and mpirun returns the ranks' 130
stopped_run "SIGUSR1 to mpirun" "$work/usr1" USR1 mpirun 130

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
