#!/usr/bin/env python3
"""Notebook-style example of eou.clearance (README "Python", docs/clearance.md).

The ISCWSA standard clearance set (tests/data/clearance/README.md): a reference well against
offsets 01-06, with the error model the set's workbook used. Run from the repository root after
scripts/setup:
    PYTHONPATH=build/python python3 scripts/examples/clearance.py
The test suite runs it (python/tests/test_eou_clearance.py).
"""
import glob

import numpy as np

import eou

# 1. The wells: survey CSVs whose metadata give the slot (slot_north_m, slot_east_m) and the
#    hole size (hole_diameter); one error model for every well.
model = eou.load_model("tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml")
reference = "tests/data/clearance/surveys/reference-well.csv"
offsets = sorted(glob.glob("tests/data/clearance/surveys/0[1-6]-well.csv"))

# 2. The separation rule (k 3.5, sigma_pa 0.5 m, S_m 0.3 m, closest point in 3-D): one row per
#    reference station and offset, as numpy columns named as the `eou clearance` table.
c = eou.clearance(reference, offsets, model, k=3.5, sigma_pa=0.5, surface_margin=0.3)
print(f"{len(c.summaries)} offsets, {len(c)} rows")
for s in c.summaries:
    print(f"  {s['offset'].split('/')[-1]}: minimum SF {s['min_sf']:.3f} at reference MD "
          f"{s['ref_md']:.0f} m ({s['status']})")

# 3. Where the reference is closest to any offset, and how much room is left there.
k = int(np.argmin(c.separation))
print(f"least separation {c.separation[k]:.2f} m: {c.offset[k].split('/')[-1]} at reference "
      f"MD {c.ref_md[k]:.0f} m, centre distance {c.cc_distance[k]:.2f} m")

# 4. The same set with the global (G) error terms the wells share removed from sigma_S
#    (correlated=True, docs/clearance.md).
cc = eou.clearance(reference, offsets, model, correlated=True)
print("min SF independent / correlated:",
      " ".join(f"{a['min_sf']:.3f}/{b['min_sf']:.3f}" for a, b in zip(c.summaries, cc.summaries)))

# 5. A DataFrame (columns and units as the CLI's), when pandas is installed.
try:
    df = c.to_pandas()
    worst = df.loc[df.groupby("offset")["sf"].idxmin(), ["offset", "ref_md", "sf", "status"]]
    print(worst.assign(offset=worst["offset"].str.split("/").str[-1]).to_string(index=False))
except ImportError:
    print("(pandas not installed: c.to_pandas() unavailable)")
