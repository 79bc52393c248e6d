#!/usr/bin/python3
"""Makes tests/report/records/ (the report test's fixture) from real
campaign records, results/experiments/homo-before-knee-stop/ (the first Homo
campaign, 12 rounds) and results/experiments/velociraptor-bar-at-homo-froude/
(a campaign judged by another bar than the method's 15 m) and
results/velociraptor/ (a campaign that bridged to its first good-quality
gait). Every record made
is one that passes `strider campaign import`'s checks: only rounds are
dropped or renumbered, never a value edited.

- homo/: that record trimmed to rounds 0-5 (round 5 is its top round), the
  totals summed over those rounds;
- homo-fixture-round0/: its round 0 alone as a record (a variant whose top
  speed is round 0's, 5.04 m/s);
- homo-fixture-nogait/: its round 7 (not good quality) alone as round 0 (a
  variant without a good-quality gait);
- experiments/velociraptor-bar-10.52/: the Velociraptor campaign's round 0
  alone, its try that was good quality at that campaign's bar, 10.52 m (in
  a group folder: a campaign at another bar is never a species' record);
- experiments/velociraptor-bridged/: results/velociraptor/'s first bridging
  round, good quality, as round 1 after the try it morphed from as round 0
  (a record whose first good-quality gait was bridged).

Run from the repository root: /usr/bin/python3 tests/report/make_fixtures.py"""
import copy
import json
import os
import shutil

SOURCE = "results/experiments/homo-before-knee-stop"
BAR_SOURCE = "results/experiments/velociraptor-bar-at-homo-froude"
OUT = "tests/report/records"


def write_record(name, doc, rounds, top, source=SOURCE):
    """rounds: [(source round number, new round number)]; top: source round of the top gait or None."""
    d = os.path.join(OUT, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(os.path.join(d, "rounds"))
    c = copy.deepcopy(doc)
    by_number = {r["round"]: r for r in doc["rounds"]}
    c["rounds"] = []
    for src, dst in rounds:
        r = copy.deepcopy(by_number[src])
        r["round"] = dst
        c["rounds"].append(r)
        for ext in ("xml", "genome"):
            shutil.copy(os.path.join(source, "rounds", f"round-{src:02d}.{ext}"),
                        os.path.join(d, "rounds", f"round-{dst:02d}.{ext}"))
    c["model_hash"] = c["rounds"][0]["model_hash"]
    c["evaluations"] = sum(r["evaluations"] for r in c["rounds"])
    c["wall_s"] = sum(r["wall_s"] for r in c["rounds"])
    if top is None:
        c["top_round"] = None
        c["top_speed_m_s"] = None
        c.pop("top_model_provenance", None)
    else:
        new_top = dict(rounds)[top]
        c["top_round"] = new_top
        c["top_speed_m_s"] = by_number[top]["best_speed_m_s"]
        shutil.copy(os.path.join(source, "rounds", f"round-{top:02d}.xml"), os.path.join(d, "top.xml"))
        shutil.copy(os.path.join(source, "rounds", f"round-{top:02d}.genome"), os.path.join(d, "top.genome"))
        if top == doc["top_round"]:
            shutil.copy(os.path.join(source, "top-kinematics.csv"), os.path.join(d, "top-kinematics.csv"))
            assert open(os.path.join(source, "top.xml")).read() == open(os.path.join(d, "top.xml")).read()
        else:
            # Counted as the exporter counts them: every <item status=...> of the top model's provenance.
            xml = open(os.path.join(d, "top.xml")).read()
            c["top_model_provenance"] = {s: xml.count(f'status="{s}"') for s in ("DERIVED", "PLACEHOLDER", "SOURCED")}
    with open(os.path.join(d, "campaign.json"), "w") as f:
        f.write(json.dumps(c, separators=(",", ":")) + "\n")


doc = json.load(open(os.path.join(SOURCE, "campaign.json")))
write_record("homo", doc, [(i, i) for i in range(6)], 5)
write_record("homo-fixture-round0", doc, [(0, 0)], 0)
write_record("homo-fixture-nogait", doc, [(7, 0)], None)
bar_doc = json.load(open(os.path.join(BAR_SOURCE, "campaign.json")))
write_record("experiments/velociraptor-bar-10.52", bar_doc, [(0, 0)], 0, BAR_SOURCE)
BRIDGED_SOURCE = "results/velociraptor"
bridged_doc = json.load(open(os.path.join(BRIDGED_SOURCE, "campaign.json")))
first_bridge = next(r for r in bridged_doc["rounds"] if r["phase"] == 2)
assert first_bridge["good_quality"], "the fixture needs a good-quality first bridging round"
start_try = int(open(os.path.join(BRIDGED_SOURCE, "rounds", f"round-{first_bridge['round']:02d}.xml")).read()
                .split("the best gait of campaign round ")[1].split(" ")[0])
write_record("experiments/velociraptor-bridged", bridged_doc, [(start_try, 0), (first_bridge["round"], 1)],
             first_bridge["round"], BRIDGED_SOURCE)
