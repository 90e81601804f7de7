#!/usr/bin/env python3
"""Notebook-style example of the survey-program, compare and Allan entry points of eou
(README "Python").

Run from the repository root after scripts/setup:
    PYTHONPATH=build/python python3 scripts/examples/program_compare.py
The test suite runs it (python/tests/test_eou_more.py).
"""
import numpy as np

import eou

# 1. A survey program (docs/survey-program.md): a gyro to 900 m, then MWD to the end.
gyro = eou.load_model("models/owsg-gyro-ns.yaml")
mwd = eou.load_model("models/iscwsa-mwd-rev5.yaml")
survey = eou.read_survey("surveys/iscwsa-1.csv")
program = eou.Program([(gyro, 900), (mwd, None)], name="gyro then MWD")
r = eou.run(program, survey, per_term=True)
print(f"{program.name}: {len(r)} stations, legs {sorted(set(r.leg.tolist()))}")
print(f"2-sigma horizontal semi-major at TD: {r.horiz_major[-1]:.2f} m")
top = sorted(r.per_term, key=lambda t: -(r.per_term[t][-1, 0, 0] + r.per_term[t][-1, 1, 1]))[:3]
print("largest horizontal terms at TD:", ", ".join(top))

# 2. The program against the MWD model alone, judged on capability against 1 % of MD (a pandas
#    DataFrame when pandas imports, else a list of dicts).
rows = eou.compare([program, mwd], [survey], ["h=1%"], policy="capability")
for row in (rows.to_dict("records") if hasattr(rows, "to_dict") else rows):
    print(f"{row['model']}: worst utilisation {row['worst_utilisation']:.3f} {row['verdict']}")

# 3. Allan deviation of a simulated gyro rate record (white noise 0.01 deg/s at 100 Hz).
rate = np.random.default_rng(1).normal(0.0, 0.01, 100_000)
a = eou.allan(rate, 100.0, type="oadev")
print(f"OADEV at tau = {a['tau'][0]:g} s: {a['deviation'][0]:.5f} deg/s")
