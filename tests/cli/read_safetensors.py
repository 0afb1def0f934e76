#!/usr/bin/python3
"""Reads a gnnav model with Python's json and numpy alone (no gnnav code) and prints, as JSON,
the metadata keys, every tensor's dtype and shape, and the values of one tensor.
Usage: read_safetensors.py MODEL.safetensors TENSOR"""
import json, struct, sys
import numpy as np

path, name = sys.argv[1], sys.argv[2]
with open(path, "rb") as f:
    data = f.read()
(n,) = struct.unpack("<Q", data[:8])
header = json.loads(data[8:8 + n].decode("utf-8"))
body = data[8 + n:]
meta = header.pop("__metadata__")
dtypes = {"F32": "<f4", "F64": "<f8", "I32": "<i4", "I64": "<i8", "U8": "u1"}
tensors = {}
for key, t in header.items():
    b, e = t["data_offsets"]
    tensors[key] = np.frombuffer(body[b:e], dtype=dtypes[t["dtype"]]).reshape(t["shape"])
print(json.dumps({"metadata_keys": sorted(meta), "config": json.loads(meta["gnnav_config"]),
                  "vocabulary": json.loads(meta["gnnav_vocabulary"]),
                  "shapes": {k: list(v.shape) for k, v in tensors.items()},
                  "values": tensors[name].astype(float).ravel().tolist()}))
