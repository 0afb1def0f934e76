#!/usr/bin/env bash
# The main job (README): install, build, and run the whole pipeline (graph, training, export,
# link-prediction evaluation, a search and a plan) on the embedded default: the household
# sample and the sample kitchen. When ../shared/data is there, the same pipeline then runs on
# the real data (configs/thor101.yaml), followed by the object-search benchmark (Table I); with
# GNNAV_VG=relationships.json(.zip), on a user's Visual Genome. Artefacts go to out/ ($GNNAV_OUT).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
GNNAV_BUILD_TARGETS=gnnav bash "$root/scripts/build.sh"  # only what the main job runs; the tests build the rest
gnnav="${GNNAV_BUILD_DIR:-$root/build}/cli/gnnav"
out=${GNNAV_OUT:-$root/out}
data=${GNNAV_SHARED_DATA:-$root/../shared/data}
mkdir -p "$out"
echo "== the embedded default: the household sample and the sample kitchen"
"$gnnav" pipeline --out "$out/sample"
if [ -n "${GNNAV_VG:-}" ]; then
  echo "== your Visual Genome: $GNNAV_VG"
  "$gnnav" pipeline --vg "$GNNAV_VG" --out "$out/vg"
fi
if [ -f "$data/vg/vg_thor101_pair_counts.tsv" ] && [ -d "$data/thor/scenes" ]; then
  echo "== the real data in $data"
  # configs/thor101.yaml names ../shared/data; a data directory elsewhere is passed as a copy
  # of the config with that path.
  cfg="$root/configs/thor101.yaml"
  if [ "$(cd "$data" && pwd)" != "$(cd "$root/../shared/data" 2>/dev/null && pwd)" ]; then
    sed "s#\.\./\.\./shared/data#$data#g" "$cfg" >"$out/thor101.yaml"
    cfg="$out/thor101.yaml"
  fi
  "$gnnav" pipeline --config "$cfg" --out "$out/thor101"
  model="$out/thor101/model.safetensors"
  echo "== the prior on its own: the furniture each pickupable type sits on, floorplans 21-30"
  "$gnnav" eval prior -q --model "$model" --data "$data/thor" --floorplans 21-30 --report "$out/prior_21-30.json"
  cat "$out/prior_21-30.md"
  echo "== object search, every method and the ablations on COS-POMDP's test episodes (floorplans 21-30)"
  methods=gnn,gnn-prior,gnn-noupdate,shuffle,nearest,vg-count,vg-support,oracle,truth,random,greedy,target-pomdp,cos-pomdp,cos-pomdp-est
  "$gnnav" eval search -q --model "$model" --data "$data/thor" --set cos21-30 --methods "$methods" \
    --report "$out/search_cos21-30.json" --png-dir "$out/search_png"
  cat "$out/search_cos21-30.md"
  echo "== the same with a two-sighting confirmation guard on every method"
  "$gnnav" eval search -q --model "$model" --data "$data/thor" --set cos21-30 --methods "$methods" --confirm 2 \
    --report "$out/search_cos21-30_confirm2.json"
  cat "$out/search_cos21-30_confirm2.md"
fi
echo "== artefacts in $out"
