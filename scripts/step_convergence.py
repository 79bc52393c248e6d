#!/usr/bin/python3
"""Prints how each species' top gait (results/SPECIES/top.xml, top.genome)
runs as the time step shrinks: one simulation per step, 1 ms down to
0.0625 ms (the model's own conservative step is 0.1 ms); a run that falls
ends there, and its distance, speed and work are up to the fall. A
morphing round's fitness is the worst of two steps (step_factors "1 0.5");
here each step is run alone, from a copy of the model with step_factors
"1".

Run: /usr/bin/python3 scripts/step_convergence.py [RESULTS_DIR] [STRIDER]
(STRIDER defaults to build/release/cli/strider)."""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "results")
strider = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "build", "release", "cli", "strider")
STEPS_S = [0.001, 0.0005, 0.00025, 0.000125, 0.0000625]

print("| species | step ms | distance m | speed m/s | stays up | net muscle work J/m |")
print("|---|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as tmp:
    for path in sorted(glob.glob(os.path.join(root, "*", "top.xml"))):
        name = os.path.basename(os.path.dirname(path))
        if not os.path.isdir(os.path.join(root, name, "rounds")) or "-" in name:
            continue  # species records only, not the sensitivity variants
        single = os.path.join(tmp, name + ".xml")
        text = re.sub(r'step_factors="[^"]*"', 'step_factors="1"', open(path).read())
        open(single, "w").write(text)
        for dt in STEPS_S:
            out = subprocess.run([strider, "simulate", "--model", single, "--genome", path[:-4] + ".genome",
                                  "--dt", repr(dt), "--json"],
                                 check=True, capture_output=True, text=True).stdout
            r = json.loads(out)
            up = "yes" if not r["fell"] else f"falls at {r['fall_time_s']:.2f} s"
            print(f"| {name} | {dt * 1000:g} | {r['distance_m']:.2f} | {r['speed_m_s']:.2f} | {up} "
                  f"| {r['mechanical_energy_j'] / r['distance_m']:.1f} |")
