#!/usr/bin/python3
"""Prints the phase-1 table of results/README.md: every committed try
(a phase-1 run, from the method's start) per model, against the bar a try
must clear (the method's 15 m, or the model's good_quality_distance_m). A branch or a continued record repeats its tries, so a try is
counted once per (model, seed, best fitness): the same seed with other try
settings is another try. Run: /usr/bin/python3 scripts/phase1_table.py"""
import glob
import json
import os
import re
import sys

METHOD_BAR_M = 15.0  # the method's bar, unless the model sets good_quality_distance_m
G_M_S2 = 9.81

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "results")


def model_facts(xml_path):
    """Leg length, time limit, start Froude number and good-quality bar (m)
    of a try's model file."""
    text = open(xml_path).read()
    leg = float(re.search(r"input leg_length_m = ([0-9.eE+-]+)", text).group(1))
    limit = float(re.search(r'<world [^>]*time_limit_s="([0-9.eE+-]+)"', text).group(1))
    froude = float(re.search(r'<start [^>]*froude="([0-9.eE+-]+)"', text).group(1))
    bar = re.search(r'<evaluation [^>]*good_quality_distance_m="([0-9.eE+-]+)"', text)
    return leg, limit, froude, float(bar.group(1)) if bar else METHOD_BAR_M


models = {}  # try model hash -> {"records", "facts", "tries": {(seed, best fitness): round}}
for path in sorted(glob.glob(os.path.join(root, "**", "campaign.json"), recursive=True)):
    c = json.load(open(path))
    record = os.path.relpath(os.path.dirname(path), root)
    for r in c["rounds"]:
        if r["phase"] != 1:
            continue
        m = models.setdefault(r["model_hash"], {"records": [], "facts": None, "tries": {}})
        if record not in m["records"]:
            m["records"].append(record)
        if m["facts"] is None:
            m["facts"] = model_facts(os.path.join(os.path.dirname(path), "rounds", f"round-{r['round']:02d}.xml"))
        m["tries"].setdefault((r["seed"], r["best_fitness"]), r)

print("| records (tries' model) | h m | time limit s | start Froude | bar m | bar: mean m/s | bar Froude | tries "
      "| good quality | upright tries falling at half step | farthest try m | evaluations "
      "| evaluations per good-quality try |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
rows = []
for digest, m in models.items():
    leg, limit, start_froude, bar = m["facts"]
    bar_speed = bar / limit
    bar_froude = bar_speed ** 2 / (G_M_S2 * leg)
    tries = list(m["tries"].values())
    good = sum(1 for r in tries if r["good_quality"])
    evals = sum(r["evaluations"] for r in tries)
    per_good = f"{evals / good:,.0f}" if good else f"> {evals:,}"
    farthest = max(r["best_fitness"] for r in tries)
    upright = [r["resimulated"] for r in tries if "resimulated" in r and not r["resimulated"]["fell"]]
    fragile = sum(1 for m in upright if m["half_step"]["fell"])
    rows.append((bar_froude, f"| {', '.join(m['records'])} ({digest[:12]}) | {leg:.3f} | {limit:g} | {start_froude:g} "
                             f"| {bar:g} | {bar_speed:.2f} | {bar_froude:.2f} | {len(tries)} | {good} "
                             f"| {fragile} of {len(upright)} | {farthest:.2f} "
                             f"| {evals:,} | {per_good} |"))
for _, row in sorted(rows):
    print(row)
