"""The report's two pictures (matplotlib, Agg backend: no display needed).

- `draw_trajectories`: the map with its regions, each robot's ground-truth path (solid)
  and localized path (dotted), its start (circle) and end (square), and a numbered marker
  where each simulator event happened (numbers as in the report's event table). Labels
  are placed greedily (`place_labels`): each at the first spot around its marker, on
  rings of growing radius, that overlaps no label and no marker placed before it, with a
  leader line when it stands off its marker.
- `draw_timeline`: one band per robot: its region over time (ground truth) as coloured
  bars, and below it one row per proposition (its actions from /R/props, its sensors from
  /R/sensors) drawn where true; event times as thin vertical lines; a legend names the
  colour of every region (so a stay too short to carry its name is still readable).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap
    from mrs_synthesis.maps.regions import RegionMap

    from .records import Event, Pose, Props

Spans = list[tuple[float, float]]     # [(t0, t1)] [s]

ROBOT_COLORS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange",
                "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray")
REGION_CMAP = "Pastel1"


def _pyplot() -> Any:
    """matplotlib.pyplot with the Agg backend (imported when a picture is drawn)."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    return plt


def draw_trajectories(path: str, occupancy: OccupancyMap, regions: RegionMap | None,
                      truth: Mapping[str, Sequence[Pose]], localized: Mapping[str, Sequence[Pose]],
                      events: Sequence[tuple[int, Event]], title: str = "") -> None:
    """Write the map PNG to `path`. `truth`/`localized`: robot -> [Pose]; `events`:
    [(number, Event)]."""
    plt = _pyplot()
    from matplotlib.patches import Polygon
    width, height = occupancy.size
    ox, oy, _ = occupancy.origin
    shade = np.where(occupancy.data > 50, 0.0, np.where(occupancy.data < 0, 0.6, 1.0))
    fig, ax = plt.subplots(figsize=(max(5.0, width * 0.6), max(4.0, height * 0.6) + 0.8),
                           dpi=100)
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1, origin="lower",
              extent=(ox, ox + width, oy, oy + height), interpolation="nearest")
    cmap = plt.get_cmap(REGION_CMAP)
    if regions is not None:
        from mrs_synthesis.maps.draw import anchor_points
        anchors = anchor_points(occupancy, regions)
        for i, region in enumerate(regions.regions):
            ax.add_patch(Polygon(region.polygon, closed=True, alpha=0.25, color=cmap(i % 9)))
            x, y = anchors[region.name]
            ax.text(x, y, region.name, fontsize=8, color="0.3", ha="center", va="center")
    for k, robot in enumerate(sorted(set(truth) | set(localized))):
        color = ROBOT_COLORS[k % len(ROBOT_COLORS)]
        gt = truth.get(robot, [])
        if gt:
            ax.plot([p.x for p in gt], [p.y for p in gt], "-", color=color, lw=1.6,
                    label=f"{robot} ground truth")
            ax.plot(gt[0].x, gt[0].y, "o", color=color, ms=8)
            ax.plot(gt[-1].x, gt[-1].y, "s", color=color, ms=7)
        loc = localized.get(robot, [])
        if loc:
            ax.plot([p.x for p in loc], [p.y for p in loc], ":", color=color, lw=1.2,
                    label=f"{robot} localized")
    ax.set_xlim(ox, ox + width)
    ax.set_ylim(oy, oy + height)
    ax.set_aspect("equal")
    for _, e in events:
        ax.plot(e.x, e.y, marker="*", color="black", ms=11, zorder=5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.tight_layout()
    fig.canvas.draw()                     # the final layout, so data map to points
    to_points = ax.transData.transform
    scale = 72.0 / fig.dpi
    label_anchors = [tuple(v * scale for v in to_points((e.x, e.y))) for _, e in events]
    labels = [str(number) for number, _ in events]
    for (number, e), (dx, dy) in zip(events, place_labels(label_anchors, labels, LABEL_SIZE)):
        far = (dx * dx + dy * dy) ** 0.5 > 9.0
        ax.annotate(str(number), (e.x, e.y), textcoords="offset points", xytext=(dx, dy),
                    fontsize=LABEL_SIZE, ha="center", va="center", zorder=6,
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.8},
                    arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.6,
                                "shrinkA": 0, "shrinkB": 4} if far else None)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or "trajectories (solid: ground truth, dotted: localized; * events)",
                 fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=4)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


LABEL_SIZE = 8          # [pt] event labels on the map


def place_labels(anchors: Sequence[Sequence[float]], labels: Sequence[str], size: float = LABEL_SIZE,
                 marker: float = 5.0) -> list[tuple[float, float]]:
    """Offsets [pt] (dx, dy) for each label of `labels` from its anchor (x, y) [pt], so
    that no two labels' boxes overlap and no label covers a marker (a square of half side
    `marker` [pt] at each anchor). Greedy, in the given order: the first free spot on rings
    of radius 8, 14, 20, ... pt, twelve directions each, starting up and to the right.
    The box of a label of n characters is about 0.62 n `size` wide and 1.2 `size` high."""
    import math
    placed = [(x - marker, y - marker, x + marker, y + marker) for x, y in anchors]
    out: list[tuple[float, float]] = []
    for (x, y), text in zip(anchors, labels):
        w, h = 0.62 * size * len(text) + 2.0, 1.2 * size
        choice: tuple[float, float, tuple[float, float, float, float]] | None = None
        for ring in range(40):
            radius = 8.0 + 6.0 * ring
            for k in range(12):
                angle = math.radians(45.0 + 30.0 * k)
                dx, dy = radius * math.cos(angle), radius * math.sin(angle)
                box = (x + dx - w / 2, y + dy - h / 2, x + dx + w / 2, y + dy + h / 2)
                if not any(_overlap(box, other) for other in placed):
                    choice = (dx, dy, box)
                    break
            if choice is not None:
                break
        if choice is None:                    # nowhere free within 240 pt: on top
            choice = (8.0, 8.0, (x, y, x + w, y + h))
        out.append((choice[0], choice[1]))
        placed.append(choice[2])
    return out


def _overlap(a: Sequence[float], b: Sequence[float]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def draw_timeline(path: str, robots: Iterable[str], region_names: Sequence[str],
                  tracks: Mapping[str, Sequence[tuple[float, float, str]]],
                  props: Mapping[str, Sequence[tuple[str, Spans]]],
                  event_times: Iterable[tuple[int, float]], end_time: float) -> None:
    """Write the timeline PNG to `path`.

    `tracks`: robot -> [(t0, t1, region)]; `props`: robot -> [(name, [(t0, t1)])] rows
    where each proposition is true; `event_times`: [(number, t)].
    """
    plt = _pyplot()
    cmap = plt.get_cmap(REGION_CMAP)
    colors = {name: cmap(i % 9) for i, name in enumerate(region_names)}
    rows: list[tuple[str, str, Any]] = []    # (label, kind, data: a track or spans)
    for robot in robots:
        rows.append((f"{robot} region", "region", tracks.get(robot, [])))
        for name, spans in props.get(robot, []):
            rows.append((f"{robot} {name}", "prop", spans))
    fig, ax = plt.subplots(figsize=(11, 0.32 * len(rows) + 1.6), dpi=100)
    least = max(end_time, 1.0) / 300.0       # [s] the narrowest bar drawn, so pulses show
    for i, (_label, kind, data) in enumerate(rows):
        y = len(rows) - 1 - i
        if kind == "region":
            for t0, t1, region in data:
                ax.barh(y, max(t1 - t0, 1e-3), left=t0, height=0.8,
                        color=colors.get(region, "white"), edgecolor="none")
                if t1 - t0 > 0.04 * max(end_time, 1.0):
                    ax.text((t0 + t1) / 2, y, region, ha="center", va="center", fontsize=6)
        else:
            for t0, t1 in data:
                ax.barh(y, max(t1 - t0, least), left=t0, height=0.5, color="0.3")
    for number, t in event_times:
        ax.axvline(t, color="tab:red", lw=0.6, alpha=0.6)
        ax.text(t, len(rows) - 0.4, str(number), fontsize=6, color="tab:red", ha="center")
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r[0] for r in reversed(rows)], fontsize=7)
    ax.set_xlim(0, max(end_time, 1.0))
    ax.set_ylim(-0.6, len(rows) - 0.1)
    ax.set_xlabel("simulated time [s]")
    ax.set_title("regions (ground truth) and propositions (bars: true); red: events",
                 fontsize=10)
    shown = [n for n in region_names if any(r == n for spans in tracks.values()
                                            for _, _, r in spans)]
    if shown:
        from matplotlib.patches import Patch
        ax.legend(handles=[Patch(color=colors[n], label=n) for n in shown], fontsize=7,
                  title="regions", title_fontsize=7, loc="center left",
                  bbox_to_anchor=(1.005, 0.5), frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def true_spans(records: Iterable[Props], name: str, end_time: float) -> Spans:
    """[(t0, t1)] where proposition `name` is true in a robot's Props records."""
    out: Spans = []
    start: float | None = None
    for p in records:
        value = bool(p.values.get(name, False))
        if value and start is None:
            start = p.t
        elif not value and start is not None:
            out.append((start, p.t))
            start = None
    if start is not None:
        out.append((start, end_time))
    return out
