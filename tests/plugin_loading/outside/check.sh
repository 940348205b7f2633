# Run by scripts/test_install_plugin.sh (FORMICA, PLUGIN, PROJECT, WORK set): a
# short grid evaluation of the plug-in's controller through --plugin, and
# `formica plugins` naming the library.
set -euo pipefail
"$FORMICA" evaluate --plugin "$PLUGIN" --world "$PROJECT/world.yaml" --params "$PROJECT/params.yaml" \
  --replicates 2 --threads 1 --out "$WORK/evaluate"
test "$(wc -l <"$WORK/evaluate/evaluations.csv")" -eq 3
"$FORMICA" plugins --plugin "$PLUGIN" | grep -F "test.straight ($(readlink -f "$PLUGIN")): "
