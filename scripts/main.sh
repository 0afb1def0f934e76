#!/usr/bin/env bash
# The main job (README): install, build, and run the pipeline on the embedded household
# sample; when ../shared/data is there, on the real data instead (and it says so).
# Artefacts go to out/ (or $GNNAV_OUT).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
gnnav="${GNNAV_BUILD_DIR:-$root/build}/cli/gnnav"
out=${GNNAV_OUT:-$root/out}
data=${GNNAV_SHARED_DATA:-$root/../shared/data}
emb="${GNNAV_BUILD_DIR:-$root/build}/glove-6b-100d.gnnv"
mkdir -p "$out"
if [ -f "$data/vg/vg150_test5k/relationships.json" ]; then
  echo "== using the real data in $data"
  echo "-- graph from real Visual Genome relationships (vg150_test5k/relationships.json)"
  "$gnnav" graph --vg "$data/vg/vg150_test5k/relationships.json" \
    --object-aliases "$data/vg/object_alias.txt" --predicate-aliases "$data/vg/predicate_alias.txt" --out "$out/graph_vg150_test5k"
  echo "-- graph from the VG150 train triplet counts"
  "$gnnav" graph --counts "$data/vg/vg150_train_triplet_counts.tsv" --predicates all --out "$out/graph_vg150"
  echo "-- graph from the VG counts between AI2-THOR classes"
  "$gnnav" graph --counts "$data/vg/vg_thor101_pair_counts.tsv" --out "$out/graph_thor101"
  "$gnnav" graph inspect "$out/graph_thor101" --category knife --top 8
  echo "-- training the GAT link predictor on each graph"
  for g in vg150 thor101; do
    "$gnnav" train --graph "$out/graph_$g" --embeddings "$emb" --out "$out/model_$g.safetensors" --report "$out/train_$g.json"
  done
  echo "-- a search for a mug in the AI2-THOR kitchen FloorPlan1, ideal detections (its knife is in a closed drawer)"
  "$gnnav" search --model "$out/model_thor101.safetensors" --vectors "$emb" --target Mug \
    --scene "$data/thor/scenes/FloorPlan1.json" --reachable "$data/thor/reachable/FloorPlan1.json" \
    --png "$out/search_FloorPlan1_Mug.png"
  echo "-- zero-shot link prediction on the 120 AI2-THOR floorplans"
  "$gnnav" eval linkpred-thor --model "$out/model_thor101.safetensors" --data "$data/thor" --graph "$out/graph_thor101" \
    --report "$out/linkpred_thor.json"
  echo "-- object search, every method on COS-POMDP's test episodes (floorplans 21-30)"
  "$gnnav" eval search --model "$out/model_thor101.safetensors" --data "$data/thor" --set cos21-30 \
    --methods gnn,random,greedy,target-pomdp,cos-pomdp,cos-pomdp-est --report "$out/search_cos21-30.json" --png-dir "$out/search_png"
else
  echo "== no real data at $data: using the embedded household sample"
  "$gnnav" graph --out "$out/graph_sample"
  "$gnnav" graph inspect "$out/graph_sample" --category knife --top 8
  echo "-- training the GAT link predictor"
  "$gnnav" train --graph "$out/graph_sample" --embeddings "$emb" --out "$out/model_sample.safetensors" --report "$out/train_sample.json"
fi
echo "== artefacts in $out"
