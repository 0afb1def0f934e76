# A small sweep on the embedded household sample: three seeds x two learning rates.
#   build/cli/gnnav pipeline --config configs/sample-sweep.yaml
# Relative paths are relative to this file. See docs/pipeline.md for every key.
name: sample-sweep
out: ../out/sample-sweep
graph:
  source: sample
train:
  epochs: 200
  heuristics: cheap
sweep:
  seed: [1, 2, 3]
  lr: [0.01, 0.005]
