#!/usr/bin/env bash
# docs/extending.md's table of the [model] keys is what `granfv keys` prints from the models'
# and basal laws' declarations.
# Usage: keys_table.sh GRANFV SOURCE_DIR
set -euo pipefail
diff <("$1" keys) <(sed -n '/^<!-- granfv keys -->$/,/^<!-- end granfv keys -->$/p' "$2/docs/extending.md" | grep '^|') \
  && echo "docs/extending.md's key table is the declarations'"
