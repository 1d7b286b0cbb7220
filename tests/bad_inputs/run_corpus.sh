#!/usr/bin/env bash
# Runs every case of cases.txt: granfv must exit 2, print a message naming the file and
# containing the expected text, and create no output directory (mesh-terrain: write nothing into
# its folder). Usage: run_corpus.sh GRANFV
set -u
granfv=$1
here=$(cd "$(dirname "$0")" && pwd)
terrain_data=$(cd "$here/../../data/terrain" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
while IFS= read -r line; do
  case "$line" in "#"* | "") continue ;; esac
  spec=${line%% | *}
  expect=${line#* | }
  read -r cmd file rest <<< "$spec"
  out="$work/out_$passed$failed"
  case "$cmd" in
    run) args=(run "$here/$file" --out "$out" --quiet) ;;
    restart) args=(run "$here/scene_ok.toml" --out "$out" --quiet --restart "$here/$file") ;;
    mesh) args=(mesh "$here/$file" ${rest:--o "$out/m.msh"}) ;;
    info) args=(info "$here/$file") ;;
    terrain)  # relative files are the corpus's, DATA/ the repository's data/terrain
      read -r -a options <<< "${rest//DATA/$terrain_data}"
      for i in "${!options[@]}"; do [ -f "$here/${options[$i]}" ] && options[$i]="$here/${options[$i]}"; done
      mkdir -p "$out"
      args=(mesh-terrain "${options[@]}" -o "$out/m.msh" --release-tif "$out/r.tif") ;;
  esac
  "$granfv" "${args[@]}" > "$work/log" 2>&1
  code=$?
  named=$(basename "$file")
  [ "$cmd" = mesh ] && [ -n "$rest" ] && named=$(basename "${rest##* }")   # mesh ... -o TARGET: the message names the target
  [ "$cmd" = terrain ] && rmdir "$out" 2> /dev/null   # written into: left, and failed below
  if [ "$code" -eq 2 ] && grep -qF -- "$expect" "$work/log" && grep -qF -- "$named" "$work/log" \
     && [ ! -e "$out" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $spec: exit $code, expected 2 and: $expect"
    sed 's/^/  | /' "$work/log"
    [ -e "$out" ] && echo "  | and it created $out"
  fi
done < "$here/cases.txt"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
