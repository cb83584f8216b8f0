#!/usr/bin/env python3
"""Derives data/procthor/assets.tsv from ProcTHOR's asset database.

Usage: scripts/procthor-assets.py ASSET_DATABASE.json > data/procthor/assets.tsv

The input is procthor/databases/asset-database.json of allenai/procthor (Apache-2.0); the
output keeps, per asset, its object type and bounding box (x, y, z in metres, y up).
"""
import json
import sys


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1], encoding="utf-8") as f:
        database = json.load(f)
    rows = []
    for object_type, assets in database.items():
        for asset in assets:
            box = asset["boundingBox"]
            rows.append((asset["assetId"], object_type, box["x"], box["y"], box["z"]))
    rows.sort()
    print("# ProcTHOR asset table: asset id, object type, bounding box x y z [m] (y up).")
    print("# Derived from ProcTHOR's asset-database.json (ProcTHOR, Allen Institute for AI,")
    print("# Apache License 2.0) by scripts/procthor-assets.py.")
    print("asset_id\tobject_type\tx\ty\tz")
    for asset_id, object_type, x, y, z in rows:
        print(f"{asset_id}\t{object_type}\t{x:.4f}\t{y:.4f}\t{z:.4f}")


if __name__ == "__main__":
    main()
