#!/usr/bin/python3
"""The round-length comparison (results/README.md "Round length"): for each
species with both records, the campaign's top speed so far (fastest
good-quality round) against the evaluations spent, with GA morphing rounds
of 150 generations (results/SPECIES/) and of 50 (results/experiments/
SPECIES-morph-50-generations/); below it, for each morphing round, the
trunk's forward speed in its start state (the state its model was morphed
to, at the end of the last whole cycle of the best it came from) over that
best's mean speed: below 1, the best slowed down towards the end of its run
and handed the next round a slower start. Writes docs/round-length.png.
Run: /usr/bin/python3 scripts/round_length_figure.py"""
import glob
import json
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
results = os.path.join(root, "results")


def progress(record):
    """(evaluations so far, top speed so far) after each round, and whether
    the campaign ended."""
    c = json.load(open(os.path.join(record, "campaign.json")))
    evals, speeds, top, spent = [], [], None, 0
    for r in c["rounds"]:
        if r.get("good_quality") is None:  # the round still open at export
            break
        spent += r["evaluations"]
        if r["good_quality"]:
            top = max(top or 0.0, r["best_speed_m_s"])
        evals.append(spent)
        speeds.append(top)
    return evals, speeds, c["state"] == "done"


def start_ratios(record):
    """(round, start trunk speed / mean speed of the best it was morphed
    from) for every morphing round."""
    c = json.load(open(os.path.join(record, "campaign.json")))
    speed = {r["round"]: r["best_speed_m_s"] for r in c["rounds"]}
    out = []
    for r in c["rounds"]:
        if r["phase"] != 2:
            continue
        xml = open(os.path.join(record, "rounds", "round-%02d.xml" % r["round"])).read()
        vx = re.search(r'<body segment="trunk"[^>]*vx_m_s="([^"]+)"', xml)
        source = re.search(r"the best gait of campaign round (\d+)", xml)
        if vx and source and speed.get(int(source.group(1))):
            out.append((r["round"], float(vx.group(1)) / speed[int(source.group(1))]))
    return out


pairs = []
for other in sorted(glob.glob(os.path.join(results, "experiments", "*-morph-50-generations"))):
    species = os.path.basename(other)[: -len("-morph-50-generations")]
    if os.path.isdir(os.path.join(results, species)):
        pairs.append((species, os.path.join(results, species), other))

fig, axes = plt.subplots(2, len(pairs), figsize=(4.2 * len(pairs), 6.4), squeeze=False,
                         gridspec_kw={"height_ratios": [3, 2]})
for ax, below, (species, rounds_150, rounds_50) in zip(axes[0], axes[1], pairs):
    for record, label, colour in ((rounds_150, "150 generations a round", "tab:blue"),
                                  (rounds_50, "50 generations a round", "tab:orange")):
        evals, speeds, ended = progress(record)
        xs = [e / 1000 for e, s in zip(evals, speeds) if s is not None]
        ys = [s for s in speeds if s is not None]
        ax.step(xs, ys, where="post", color=colour, label=label + ("" if ended else " (running)"))
        ax.plot(xs, ys, ".", color=colour, markersize=4)
        if ended and xs:
            ax.plot(xs[-1], ys[-1], "s", color=colour, markersize=6)
        ratios = start_ratios(record)
        below.plot([r for r, _ in ratios], [q for _, q in ratios], ".-", color=colour, markersize=4, linewidth=0.8)
    ax.set_title(species.capitalize())
    ax.set_xlabel("evaluations (thousands)")
    ax.set_ylabel("top speed so far (m/s)")
    ax.set_ylim(bottom=0)
    ax.set_xlim(left=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    below.axhline(1.0, color="grey", linewidth=0.6)
    below.set_xlabel("round")
    below.set_ylabel("start speed / previous\nbest's mean speed")
    below.grid(alpha=0.3)
fig.suptitle("Gait morphing with GA rounds of 150 or 50 generations from the same tries\n"
             "(seed 1; a square: the campaign ended)", fontsize=9)
fig.tight_layout()
out = os.path.join(root, "docs", "round-length.png")
fig.savefig(out, dpi=150, metadata={"Software": None})
print(out)
