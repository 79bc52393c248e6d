#!/usr/bin/python3
"""Draws the report's figures and animations from the CSV files that
`strider report` wrote into OUT (docs/report.md), and from nothing else:
figure1-4 (.png, .svg) and SPECIES.gif. The same CSV files give the same
images: no timestamps, a fixed SVG hash salt.

Run: /usr/bin/python3 scripts/report_figures.py OUT   (strider report runs it)"""
import csv
import importlib.util
import math
import os
import sys
import textwrap

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.patches
    import matplotlib.ticker
    import matplotlib.transforms
    import numpy as np
    from matplotlib.animation import FuncAnimation, PillowWriter

    if importlib.util.find_spec("PIL") is None:  # matplotlib's PillowWriter writes the GIFs with it
        raise ImportError("No module named 'PIL'")
except ImportError as e:
    sys.exit(f"report_figures.py: {e}: install python3-matplotlib, python3-numpy and python3-pil "
             "(bash scripts/install-deps.sh) and run it with /usr/bin/python3")

EXTANT_MARK = dict(marker="o", color="#1f4e79", markerfacecolor="#1f4e79", linestyle="none")
EXTINCT_MARK = dict(marker="s", color="#a0331e", markerfacecolor="white", markeredgewidth=1.3, linestyle="none")
NEAR, FAR, TRUNK = "#1f4e79", "#8fb3d9", "#222222"
LEGS = [("hip_left", "knee_left", "ankle_left", "toe_left"), ("hip_right", "knee_right", "ankle_right", "toe_right")]
ANIMATION_FPS = 25  # the frames are 40 ms apart: real time

plt.rcParams.update({
    "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "svg.hashsalt": "strider-report",
    "axes.spines.top": False, "axes.spines.right": False,
})


def read(out, name):
    with open(os.path.join(out, name), newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else None


def genus(species):
    return species[:1].upper() + species[1:]


def save(fig, out, stem):
    fig.savefig(os.path.join(out, stem + ".png"), dpi=200, metadata={"Software": None})
    fig.savefig(os.path.join(out, stem + ".svg"), metadata={"Date": None})
    plt.close(fig)


def point(row, name, h, x0=0.0):
    return ((float(row[name + "_x"]) - x0) / h, float(row[name + "_y"]) / h)


def draw_stick(ax, row, h, x0, near=NEAR, far=FAR, trunk=TRUNK, far_alpha=1.0, scale=1.0):
    """One stick figure: the right (far) leg, the left (near) leg, the trunk."""
    for leg, c, lw, a in ((LEGS[1], far, 0.9, far_alpha), (LEGS[0], near, 1.2, 1.0)):
        xs, ys = zip(*(point(row, p, h, x0) for p in leg))
        ax.plot(xs, ys, color=c, lw=lw * scale, alpha=a, solid_capstyle="round")
    xs, ys = zip(*(point(row, p, h, x0) for p in ("trunk_front", "trunk_rear")))
    ax.plot(xs, ys, color=trunk, lw=1.8 * scale, solid_capstyle="round")


# Where a point's label may go, in order of preference: (dx, dy) in points, alignment.
LABEL_SPOTS = [(6, 4, "left", "bottom"), (6, -4, "left", "top"), (-6, 4, "right", "bottom"),
               (-6, -4, "right", "top"), (0, 7, "center", "bottom"), (0, -7, "center", "top"),
               (9, 0, "left", "center"), (-9, 0, "right", "center"), (6, 12, "left", "bottom"),
               (-6, 12, "right", "bottom"), (6, -12, "left", "top"), (-6, -12, "right", "top")]
# Farther spots, for a crowded cluster: drawn with a leader line to the marker,
# so the label cannot be read as a nearer point's.
LEADER_SPOTS = [(0, 24, "center", "bottom"), (0, -24, "center", "top"), (14, 22, "left", "bottom"),
                (14, -22, "left", "top"), (-14, 22, "right", "bottom"), (-14, -22, "right", "top"),
                (0, 40, "center", "bottom"), (0, -40, "center", "top"), (20, 36, "left", "bottom"),
                (20, -36, "left", "top"), (-20, 36, "right", "bottom"), (-20, -36, "right", "top")]
LEADER = dict(arrowstyle="-", lw=0.5, color="#888888", shrinkA=1, shrinkB=4)


def label_points(ax, points, xs, ys):
    """Labels each point with its species (italic, * if provisional) at a spot where the label
    overlaps no other label, keeps clear of every other marker, is nearer its own marker than any
    other (or joined to it by a leader line, so it cannot be read as another point's) and stays
    inside the axes; where no arrangement does, the one costing least that a few rounds of moving
    one label at a time find. Nearer spots first. Call after the layout is fixed."""
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    centres = ax.transData.transform(list(zip(xs, ys)))

    def squares(half_pt):
        """A square of half side half_pt points around every marker, in pixels."""
        r = half_pt * fig.dpi / 72
        return [matplotlib.transforms.Bbox([[cx - r, cy - r], [cx + r, cy + r]]) for cx, cy in centres]
    markers = squares(10)  # a marker with room to tell the labels apart: what a label must not cover
    cores = squares(5)  # the marker itself, with a little room: what a leader line must not cross

    def overlap(a, b):
        w = min(a.x1, b.x1) - max(a.x0, b.x0)
        h = min(a.y1, b.y1) - max(a.y0, b.y0)
        return w * h if w > 0 and h > 0 else 0.0

    def gap(box, c):
        """Distance in pixels from point c to the nearest part of box."""
        return math.hypot(max(box.x0 - c[0], 0, c[0] - box.x1), max(box.y0 - c[1], 0, c[1] - box.y1))

    def crossed(line, box):
        """How many of a leader line's points lie in box (a label or marker it would be read against)."""
        return sum(box.x0 <= x <= box.x1 and box.y0 <= y <= box.y1 for x, y in line)

    spots = [(spot, False) for spot in LABEL_SPOTS] + [(spot, True) for spot in LEADER_SPOTS]
    names = [genus(p["species"]) + ("*" if p["provisional"] == "1" else "") for p in points]
    # Per point, each spot's box and what it costs on its own: other markers covered by the label or
    # its leader line, the part outside the axes, a label read as a nearer point's; plus one per spot
    # further down the list, so that of equals the nearer spot wins.
    options = []
    for i, name in enumerate(names):
        mine = []
        for n, ((dx, dy, ha, va), leader) in enumerate(spots):
            t = ax.annotate(f"$\\it{{{name}}}$", (xs[i], ys[i]), xytext=(dx, dy), textcoords="offset points",
                            ha=ha, va=va, fontsize=8)
            box = t.get_window_extent(renderer)
            t.remove()
            cost = sum(overlap(box, m) for k, m in enumerate(markers) if k != i) + n
            cost += box.width * box.height - overlap(box, inside)
            if not leader and any(gap(box, c) < gap(box, centres[i]) for k, c in enumerate(centres) if k != i):
                cost += box.width * box.height
            # A leader line, as points along it from the marker to the label.
            near = (min(max(centres[i][0], box.x0), box.x1), min(max(centres[i][1], box.y0), box.y1))
            line = [(centres[i][0] + f * (near[0] - centres[i][0]), centres[i][1] + f * (near[1] - centres[i][1]))
                    for f in (0.3, 0.45, 0.6, 0.75, 0.9)] if leader else []
            cost += 100 * sum(crossed(line, m) for k, m in enumerate(cores) if k != i)
            mine.append((box, cost, line))
        options.append(mine)

    def lines_cross(a, b):
        """Whether two leader lines (their first and last points) cross."""
        if not a or not b:
            return False

        def side(p, q, r):
            return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        (p1, p2), (q1, q2) = (a[0], a[-1]), (b[0], b[-1])
        return side(p1, p2, q1) * side(p1, p2, q2) < 0 and side(q1, q2, p1) * side(q1, q2, p2) < 0

    def cost_of(i, n, chosen):
        box, cost, line = options[i][n]
        for k in chosen:
            if k != i:
                other_box, _, other_line = options[k][chosen[k]]
                cost += overlap(box, other_box)
                cost += 100 * (crossed(line, other_box) + crossed(other_line, box) + 5 * lines_cross(line, other_line))
        return cost

    chosen = {}
    for i in sorted(range(len(points)), key=lambda k: (xs[k], ys[k])):  # left to right, as read
        chosen[i] = min(range(len(spots)), key=lambda n: cost_of(i, n, chosen))
    for _ in range(10):  # move one label at a time while that lowers the total
        moved = False
        for i in chosen:
            n = min(range(len(spots)), key=lambda n: cost_of(i, n, chosen))
            if cost_of(i, n, chosen) < cost_of(i, chosen[i], chosen):
                chosen[i], moved = n, True
        if not moved:
            break
    for i, n in chosen.items():
        (dx, dy, ha, va), leader = spots[n]
        ax.annotate(f"$\\it{{{names[i]}}}$", (xs[i], ys[i]), xytext=(dx, dy), textcoords="offset points",
                    ha=ha, va=va, fontsize=8, arrowprops=LEADER if leader else None)


def species_legend(ax, extra, ncol=2):
    """The extant/extinct markers (always both) and any extra entries, above the axes."""
    entries = [(plt.Line2D([], [], ms=6, **EXTANT_MARK), "extant"),
               (plt.Line2D([], [], ms=6, **EXTINCT_MARK), "extinct")] + extra
    ax.legend([e for e, _ in entries], [t for _, t in entries], loc="lower left", bbox_to_anchor=(0, 1.01),
              ncol=ncol, frameon=False, borderaxespad=0, handletextpad=0.4, columnspacing=1.2)


def provisional_note(fig, points):
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    if any(p["provisional"] == "1" for p in points):
        fig.text(0.01, 0.01, "* provisional: its campaign has not reached its plateau; the speed may still rise",
                 fontsize=7, color="#444444")


def figure1(out, species_rows, frames):
    """Stick figures of one whole cycle per species, in units of leg length."""
    by_species = {}
    for f in frames:
        by_species.setdefault(f["species"], []).append(f)
    # A common x range: the longest cycle's travel plus each figure's reach.
    spans = []
    for s in species_rows:
        fr = by_species.get(s["species"])
        if fr:
            h = float(s["leg_length_m"])
            x0 = float(fr[0]["trunk_com_x"])
            xs = [point(r, p, h, x0)[0] for r in fr for p in ("toe_left", "toe_right", "trunk_front", "trunk_rear")]
            spans.append((min(xs), max(xs)))
    x_lo = min([a for a, _ in spans], default=-1.0) - 0.2
    x_hi = max([b for _, b in spans], default=4.0) + 0.2
    cols, rows = 2, math.ceil(len(species_rows) / 2)
    fig, axes = plt.subplots(rows, cols, figsize=(7.2, 1.55 * rows + 0.4), sharex=True, sharey=True,
                             squeeze=False)
    cmap = plt.get_cmap("viridis")
    for k, s in enumerate(species_rows):
        ax = axes[k // cols][k % cols]
        ax.axhline(0, color="#777777", lw=0.8)
        fr = by_species.get(s["species"])
        if fr:
            h = float(s["leg_length_m"])
            x0 = float(fr[0]["trunk_com_x"])
            for i, r in enumerate(fr):
                c = cmap(0.85 * i / max(1, len(fr) - 1))
                draw_stick(ax, r, h, x0, near=c, far=c, trunk=c, far_alpha=0.4)
            label = f"$\\it{{{genus(s['species'])}}}$  {float(s['top_speed_m_s']):.2f} m/s"
            if s["status"] == "provisional":
                label += " (provisional)"
            ax.set_title(label + f",  h = {h:.2f} m", loc="left")
        else:
            ax.set_title(f"$\\it{{{genus(s['species'])}}}$", loc="left")
            ax.text(0.5, 0.5, s["status"], transform=ax.transAxes, ha="center", va="center", color="#666666")
        ax.set_aspect("equal")
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(-0.1, 1.6)
    for ax in axes[-1]:
        ax.set_xlabel("x / h (from the cycle's start)")
    for row in axes:
        row[0].set_ylabel("y / h")
    for k in range(len(species_rows), rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout(h_pad=0.6, w_pad=1.0, rect=(0, 0.045, 1, 1))
    fig.text(0.01, 0.006, "The last whole cycle of each top gait, a frame every tenth of a cycle, dark (first) to light "
             "(last);\nleft leg solid, right leg faint. Lengths in units of leg length h.", fontsize=7, color="#444444")
    save(fig, out, "figure1")


def figure2(out, points, table):
    """Top speed against body mass (log axis), extant and extinct marked apart."""
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    ranged = False
    for p in points:
        # The spread of the ended campaigns on the species' model, where there are several.
        if int(p.get("campaigns_in_range") or 0) > 1:
            ax.plot([float(p["mass_kg"])] * 2, [float(p["range_low_m_s"]), float(p["range_high_m_s"])],
                    color="#999999", lw=1.2, marker="_", ms=7, zorder=1)
            ranged = True
        mark = EXTANT_MARK if p["extant"] == "1" else EXTINCT_MARK
        ax.plot(float(p["mass_kg"]), float(p["top_speed_m_s"]), ms=6, zorder=2, **mark)
    with_gait = {p["species"] for p in points}
    missing = [float(r["mass_kg"]) for r in table if r["species"] not in with_gait]
    if missing:
        ax.plot(missing, [0] * len(missing), marker="|", ms=10, color="#999999", linestyle="none", clip_on=False)
    speeds = [float(p["top_speed_m_s"]) for p in points]
    highest = [float(p.get("range_high_m_s") or p["top_speed_m_s"]) for p in points]
    ax.set_xscale("log")
    masses = [float(r["mass_kg"]) for r in table]
    ax.set_xlim(min(masses) / 2.5, max(masses) * 2.5)
    ax.set_ylim(0, max(highest + [5.0]) * 1.25)
    ax.set_xlabel("body mass (kg)")
    ax.set_ylabel("top speed (m/s)")
    extra = []
    if ranged:
        extra.append((plt.Line2D([], [], color="#999999", lw=1.2, marker="_", ms=7),
                      "range: its own and the ended campaigns on its model"))
    if missing:
        extra.append((plt.Line2D([], [], marker="|", ms=10, color="#999999", linestyle="none"),
                      "no top gait yet (its mass)"))
    species_legend(ax, extra)
    provisional_note(fig, points)
    label_points(ax, points, [float(p["mass_kg"]) for p in points], speeds)
    save(fig, out, "figure2")


def figure3(out, points, fit):
    """l/h against u^2/(g h), log-log, the fitted power law and Alexander's stride law."""
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    fr = [float(p["froude"]) for p in points]
    lh = [float(p["relative_stride"]) for p in points]
    x_lo = min(fr + [0.5]) / 2
    x_hi = max(fr + [20.0]) * 4  # room for the labels of the fastest gaits, right of their markers
    xs = np.logspace(math.log10(x_lo), math.log10(x_hi), 50)
    ax.plot(xs, 2.3 * xs ** 0.3, color="#888888", lw=1.2, label="Alexander (1976): $l/h = 2.3\\,(u^2/gh)^{0.3}$")
    coefficient, exponent = num(fit, "coefficient"), num(fit, "exponent")
    if coefficient is not None:
        xf = np.logspace(math.log10(min(fr) / 1.3), math.log10(max(fr) * 1.3), 50)
        ax.plot(xf, coefficient * xf ** exponent, color="#a0331e", lw=1.2, ls="--",
                label=f"fit ({fit['points']} species): $l/h = {coefficient:.3g}\\,(u^2/gh)^{{{exponent:.3g}}}$")
    for p, x, y in zip(points, fr, lh):
        ax.plot(x, y, ms=6, **(EXTANT_MARK if p["extant"] == "1" else EXTINCT_MARK))
    if coefficient is None:
        n = int(fit["points"])
        ax.text(0.98, 0.04, f"power law not fitted: {n} point{'s' if n != 1 else ''}, needs at least 2",
                transform=ax.transAxes, ha="right", fontsize=7, color="#444444")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(min(lh + [2.3 * x_lo ** 0.3]) / 1.5, max(lh + [2.3 * x_hi ** 0.3]) * 1.6)
    ax.set_xlabel("Froude number $u^2/(g\\,h)$")
    ax.set_ylabel("relative stride length $l/h$")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator([0.5, 1, 2, 3, 5, 10, 20]))
    lines = [(line, line.get_label()) for line in ax.get_lines() if not line.get_label().startswith("_")]
    species_legend(ax, lines)
    provisional_note(fig, points)
    label_points(ax, points, fr, lh)
    save(fig, out, "figure3")


def value_key(v):
    try:
        return (0, float(v["value"]), v["record"])
    except ValueError:
        return (1, 0.0, v["record"])


# How Figure 4 names a builder override's value (strider build-model --help).
OVERRIDE_LABELS = {
    "extensor-mass-percent": lambda v: f"extensor\nmass\n{v} %",
    "vmax": lambda v: f"Vmax\n{v}\nlengths/s",
    "stress-pa": lambda v: f"muscle\nstress\n{float(v) / 1000:g} kPa",
    "flexor-share": lambda v: f"flexor\nshare\n{v}",
}


def override_label(v):
    label = OVERRIDE_LABELS.get(v["parameter"])
    if label and v["value"]:
        return label(v["value"])
    return v["parameter"].replace("-", "-\n") + ("\n" + v["value"] if v["value"] else "")


def figure4(out, variants):
    """Sensitivity: each variant's top speed relative to its species' record, bars grouped by species."""
    fig, ax = plt.subplots(figsize=(5.6, 3.6))
    if not variants:
        ax.axis("off")
        ax.text(0.5, 0.5, "No sensitivity sweep records yet\n(results/SPECIES-OVERRIDE-VALUE/, made by strider sweep)",
                transform=ax.transAxes, ha="center", va="center", color="#444444")
        save(fig, out, "figure4")
        return
    order = ["tyrannosaurus", "homo"]
    groups = sorted({v["species"] for v in variants}, key=lambda s: (order.index(s) if s in order else 9, s))
    parameters = sorted({v["parameter"] for v in variants})
    colours = {p: plt.get_cmap("tab10")(i % 10) for i, p in enumerate(parameters)}
    top = max([num(v, "relative_speed") or 1.0 for v in variants] + [1.0]) * 1.25
    x, ticks, labels, group_centres = 0.0, [], [], []
    for g in groups:
        members = sorted((v for v in variants if v["species"] == g), key=lambda v: (v["parameter"], value_key(v)))
        start = x
        for v in members:
            rel = num(v, "relative_speed")
            if rel is not None:
                provisional = v["provisional"] == "1"
                ax.bar(x, rel, width=0.75, color=colours[v["parameter"]], hatch="///" if provisional else None,
                       edgecolor="#333333" if provisional else colours[v["parameter"]], lw=0.5)
                ax.text(x, rel + 0.015 * top, f"{rel:.2f}", ha="center", va="bottom", fontsize=7)
            else:
                # Two lines at most, so a long status stays below the legend.
                ax.text(x, 0.03 * top, textwrap.fill(v["status"], 32), rotation=90, ha="center", va="bottom",
                        fontsize=7, color="#444444", linespacing=1.1,
                        bbox=dict(facecolor="white", edgecolor="none", pad=1))
            ticks.append(x)
            labels.append(override_label(v))
            x += 1
        group_centres.append(((start + x - 1) / 2, g))
        x += 0.6
    ax.axhline(1.0, color="#333333", lw=0.8, ls="--", label="baseline: the species' own record")
    ax.set_xlim(-0.6, x - 1.0)
    ax.set_ylim(0, top)
    ax.set_xticks(ticks)
    ax.set_xticklabels(labels, fontsize=7)
    for c, g in group_centres:
        ax.annotate(f"$\\it{{{genus(g)}}}$", (c, 0), xycoords=("data", "axes fraction"), xytext=(0, -40),
                    textcoords="offset points", ha="center", va="top")
    ax.set_ylabel("top speed / baseline top speed")
    handles = [plt.Line2D([], [], color="#333333", lw=0.8, ls="--")]
    names = ["baseline: the species' own record"]
    if any(v["provisional"] == "1" for v in variants):
        handles.append(matplotlib.patches.Patch(facecolor="white", edgecolor="#333333", hatch="///"))
        names.append("provisional (a campaign not at its plateau)")
    ax.legend(handles, names, loc="lower left", bbox_to_anchor=(0, 1.01), frameon=False, borderaxespad=0)
    fig.subplots_adjust(left=0.12, right=0.98, top=0.86, bottom=0.22)
    save(fig, out, "figure4")


def animation(out, species, h, frames):
    """The whole top run, the camera following the trunk, ground marks moving under it."""
    xc = [float(f["trunk_com_x"]) for f in frames]
    names = [p for leg in LEGS for p in leg] + ["trunk_front", "trunk_rear"]
    reach = max(abs(float(f[p + "_x"]) - c) for f, c in zip(frames, xc) for p in names)
    top = max(float(f[p + "_y"]) for f in frames for p in names)
    half = reach + 0.25 * h
    y_lo, y_hi = -0.12 * h, top + 0.55 * h  # room above the figure for the text
    fig, ax = plt.subplots(figsize=(4.0, 4.0 * (y_hi - y_lo) / (2 * half)), dpi=80)
    spacing = 10 ** math.floor(math.log10(h)) * (5 if h / 10 ** math.floor(math.log10(h)) >= 3 else 2) / 2

    def draw(k):
        ax.clear()
        f, c = frames[k], xc[k]
        ax.set_xlim(c - half, c + half)
        ax.set_ylim(y_lo, y_hi)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.axhline(0, color="#555555", lw=1)
        first = math.floor((c - half) / spacing)
        for i in range(first, first + int(2 * half / spacing) + 2):
            ax.plot([i * spacing, i * spacing - 0.04 * h], [0, -0.08 * h], color="#555555", lw=0.8)
        draw_stick(ax, f, 1.0, 0.0, scale=1.6)
        t = float(f["time_s"])
        speed = num(f, "speed_m_s")
        lines = f"$\\it{{{genus(species)}}}$\nt = {t:.2f} s"
        if speed is not None:
            lines += f"\n{speed:.1f} m/s (mean over the last cycle)"
        ax.text(0.02, 0.98, lines, transform=ax.transAxes, va="top", fontsize=8, linespacing=1.3)

    fig.subplots_adjust(0, 0, 1, 1)
    anim = FuncAnimation(fig, draw, frames=len(frames))
    anim.save(os.path.join(out, species + ".gif"), writer=PillowWriter(fps=ANIMATION_FPS))
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: /usr/bin/python3 scripts/report_figures.py OUT  (OUT: strider report's output folder)")
    out = sys.argv[1]
    table = read(out, "table1.csv")
    species_rows = read(out, "figure1.csv")
    figure1(out, species_rows, read(out, "figure1-frames.csv"))
    figure2(out, read(out, "figure2.csv"), table)
    figure3(out, read(out, "figure3.csv"), read(out, "figure3-fit.csv")[0])
    figure4(out, read(out, "figure4.csv"))
    for s in species_rows:
        path = os.path.join(out, f"animation-{s['species']}.csv")
        if s["top_speed_m_s"] and os.path.exists(path):
            animation(out, s["species"], float(s["leg_length_m"]), read(out, f"animation-{s['species']}.csv"))


if __name__ == "__main__":
    main()
