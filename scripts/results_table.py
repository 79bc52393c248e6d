#!/usr/bin/python3
"""Prints results/README.md's table from the committed campaign records
(results/*/campaign.json): one row per campaign, its top-speed round's gait
as re-simulated by the exporting build. Run: /usr/bin/python3 scripts/results_table.py"""
import glob
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "results")
print("| record | species model | state | top speed m/s | cycle time s | stride m | l/h | Froude | rounds (good quality) "
      "| morphing rounds by | evaluations | to the top speed | wall h | stays up at half step | S/D/P |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for path in sorted(glob.glob(os.path.join(root, "*", "campaign.json"))):
    c = json.load(open(path))
    name = os.path.basename(os.path.dirname(path))
    rounds = c["rounds"]
    good = sum(1 for r in rounds if r.get("good_quality"))
    top = next((r for r in rounds if r["round"] == c.get("top_round")), None)
    if top is None:
        gait = ["-"] * 5
        half = "-"
        to_top = "-"
    else:
        g = top["resimulated"]
        gait = [f"{g['speed_m_s']:.2f}", f"{g['cycle_time_s']:.3f}", f"{g['stride_length_m']:.2f}",
                f"{g['relative_stride']:.2f}", f"{g['froude']:.2f}"]
        hs = g.get("half_step", {})
        half = f"{'no' if hs.get('fell') else 'yes'} ({hs.get('dt_s', 0) * 1000:g} ms)"
        # The measure: what the campaign spent until its top round ended.
        to_top = f"{sum(r['evaluations'] for r in rounds if r['round'] <= top['round']):,}"
    p = c.get("top_model_provenance", {})
    sdp = f"{p.get('SOURCED', '-')}/{p.get('DERIVED', '-')}/{p.get('PLACEHOLDER', '-')}"
    state = c["state"] + ("" if not c.get("outcome") else ": " + c["outcome"])
    # Records from before morph_optimiser ran every round with the campaign's optimiser.
    morph = c.get("morph_optimiser") or c["optimiser"]
    print(f"| {name} | {c['name']} | {state} | {gait[0]} | {gait[1]} | {gait[2]} | {gait[3]} | {gait[4]} "
          f"| {len(rounds)} ({good}) | {morph} | {c['evaluations']:,} | {to_top} | {c['wall_s'] / 3600:.2f} | {half} "
          f"| {sdp} |")
