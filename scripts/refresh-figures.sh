#!/usr/bin/env bash
# Re-measure every figure of the README and docs/: run the reports and the bench, copy the
# JSON they write into docs/data/, and render the figures from it (`docs-figures`).
#
#   scripts/refresh-figures.sh [--accuracy] [--threejs]
#
# About 15-35 minutes on 2 cores, most of it `ssgi bench --profile full`; run it on an idle
# machine, since every time in the docs comes from this one run. --accuracy also reruns
# scripts/accuracy-table.sh (about 10 minutes more); --threejs reruns tools/threejs/measure.mjs
# (needs Node.js and Chromium). `tests/docs_figures.rs` fails when a figure no longer matches
# the JSON here; the JSON itself records the machine and adapter it was measured on.
set -euo pipefail
# (All in a function, read whole before it runs: editing this file while it runs is safe.)
main() {
cd "$(dirname "$0")/.."
accuracy=false threejs=false
for a in "$@"; do
  case $a in
    --accuracy) accuracy=true ;;
    --threejs) threejs=true ;;
    *) echo "usage: scripts/refresh-figures.sh [--accuracy] [--threejs]" >&2; exit 2 ;;
  esac
done
cargo build --release -q
ssgi=target/release/ssgi
out=target/figures
mkdir -p "$out" docs/data

# The registry as the docs list it.
$ssgi techniques --json > docs/data/techniques.json

# scene, then the report's own arguments (the docs say which).
reports=(
  "cornell-box"
  "courtyard"
  "red-green --radius 1"
  "spots --spp 4096"
)
for r in "${reports[@]}"; do
  read -r scene args <<<"$r"
  echo "report $scene $args" >&2
  # shellcheck disable=SC2086
  $ssgi report --scene "$scene" $args --out "$out/$scene" >/dev/null
  cp "$out/$scene/report.json" "docs/data/report-$scene.json"
done

# The pictures: the README's strip of the courtyard (truth, SSAO, its hemisphere variant, HBAO,
# GTAO) and the SSDO study's, from the reports' own images.
cargo run --release -q -p ssgi-tools --bin picture-strip -- docs/report-courtyard-techniques.png \
  "$out"/courtyard/{ao-truth,ssao,ssao-hemisphere,hbao,gtao}.png
cp "$out/spots/ssdo-prefilter.png" docs/ssdo-prefilter.png

# The sequence studies of docs/temporal.md (about 2 minutes).
scripts/sequence-study.sh

echo "bench --profile full" >&2
$ssgi bench --profile full --json --out docs/data/bench.json >/dev/null

if $accuracy; then scripts/accuracy-table.sh; fi
if $threejs; then
  (cd tools/threejs && npm ci --silent && node measure.mjs --out ../../target/threejs >/dev/null)
  cp target/threejs/threejs.json docs/data/threejs-cornell-box.json
fi

cargo run --release -q -p ssgi-tools --bin docs-figures
}
main "$@"
exit
