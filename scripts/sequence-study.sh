#!/usr/bin/env bash
# The sequence studies of docs/temporal.md, written to docs/data/sequence-*.json:
#   - passing: every family's techniques with and without accumulation over the passing scene
#     (the notes' claim on SSDO's indirect light, beside AO and the RSM gather);
#   - budget: GTAO at 1, 2, 4 slices per frame accumulated against 8, 16, 32 in one frame;
#   - still: a still view of the Cornell box, 1-slice GTAO accumulated as a running mean
#     (convergence), with both of GTAO's normalisations.
# About 3 minutes on 2 cores (the truths at 1024 rays per pixel dominate).
set -euo pipefail
main() {
cd "$(dirname "$0")/.."
cargo build --release -q
ssgi=target/release/ssgi
out=target/sequences
mkdir -p "$out" docs/data
run() {
  local name=$1; shift
  echo "sequence $name" >&2
  $ssgi sequence "$@" --out "$out/$name" >/dev/null
  cp "$out/$name/sequence.json" "docs/data/sequence-$name.json"
}
run passing --scene passing --spp 1024 --accumulate \
  --technique gtao --technique vbao --technique ssdo --technique ssdo-indirect \
  --technique ssilvb --technique rsm-gather
run budget --scene passing --spp 1024 --accumulate \
  --variant gtao:slices=1 --variant gtao:slices=2 --variant gtao:slices=4 \
  --variant gtao:slices=8 --variant gtao:slices=16 --variant gtao:slices=32
run still --scene cornell-box --width 160 --height 160 --still --frames 32 --spp 1024 \
  --accumulate --set temporal.alpha=0 --set temporal.clip=false \
  --variant gtao:slices=1,blur=false --variant gtao:slices=16,blur=false \
  --variant gtao:slices=1,blur=false,per_slice=true --variant gtao:slices=16,blur=false,per_slice=true
}
main "$@"
exit
