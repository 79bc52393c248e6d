#!/usr/bin/python3
"""Prints the bridging table of results/README.md: every committed campaign
record with bridging rounds (docs/campaigns.md "Bridging"), the try it
bridged from, how many bridging rounds it took to the first good-quality
gait, and what its morphing rounds reached from there.
Run: /usr/bin/python3 scripts/bridging_table.py [RESULTS_DIR]"""
import glob
import json
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "results")


def distance_m(r):
    """A round's best's distance as the exporter re-simulated it (its model's fitness run)."""
    return r["resimulated"]["distance_m"]


def source_round(record_dir, round_number):
    """The round a morphed round's model was made from (its start state's provenance)."""
    text = open(os.path.join(record_dir, "rounds", f"round-{round_number:02d}.xml")).read()
    return int(re.search(r"the best gait of campaign round (\d+)", text).group(1))


print("| record | tries | bridged from | bridging rounds | first good-quality gait m (m/s) | morphing rounds after it "
      "| top speed m/s (round) | evaluations (to first good; to top) | state |")
print("|---|---|---|---|---|---|---|---|---|")
for path in sorted(glob.glob(os.path.join(root, "**", "campaign.json"), recursive=True)):
    c = json.load(open(path))
    rounds = c["rounds"]
    record_dir = os.path.dirname(path)
    first_good = next((i for i, r in enumerate(rounds) if r.get("good_quality")), None)
    bridging = [r for r in rounds if r.get("bridging")]  # as the exporter marks them
    if not bridging:
        continue
    tries = [r for r in rounds if r["phase"] == 1]
    start = source_round(record_dir, bridging[0]["round"])
    start_round = rounds[start]
    evals_to = lambda n: sum(r.get("evaluations", 0) for r in rounds[:n + 1])
    if first_good is None:
        good = "none"
        after = "-"
        to_first = "-"
    else:
        g = rounds[first_good]
        good = f"{distance_m(g):.2f} ({g['best_speed_m_s']:.2f}), round {g['round']}"
        after = str(sum(1 for r in rounds[first_good + 1:] if r.get("good_quality") is not None))
        to_first = f"{evals_to(first_good):,}"
    top = c.get("top_round")
    top_text = f"{c['top_speed_m_s']:.2f} ({top})" if top is not None else "-"
    to_top = f"{evals_to(top):,}" if top is not None else "-"
    outcome = c.get("outcome") or ""
    if outcome.startswith("gait morphing found no good-quality gait"):
        outcome = "no whole cycle left to morph from"
    else:  # "plateau", "round limit", "no good-quality gait": the outcome's first words
        outcome = outcome.split(":")[0].split(" (")[0]
    state = c["state"] + (": " + outcome if outcome else "")
    print(f"| {os.path.relpath(record_dir, root)} | {len(tries)} | try {start + 1} (round {start}, "
          f"{distance_m(start_round):.2f} m) | {len(bridging)} | {good} | {after} | {top_text} "
          f"| {c['evaluations']:,} ({to_first}; {to_top}) | {state} |")
