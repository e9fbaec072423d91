"""What every benchmark shares: result rows, the printed table, the JSON file.

A row is ``{"case", "metric", "value", "unit"}`` plus, when a peer tool ran on the same
case in the same run, ``"peer"`` and ``"peer_value"`` (../shared/DESIGN.md, "Benchmarks").
Benchmarks are not tests: they assert nothing about time.
"""

import json
import os
import platform
import time
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


class Results:
    """Collects rows; `write()` prints the table and writes bench/results/NAME.json."""

    def __init__(self, name):
        self.name = name
        self.rows = []
        self.started = time.time()

    def add(self, case, metric, value, unit, peer=None, peer_value=None, **extra):
        row = {"case": case, "metric": metric, "value": value, "unit": unit}
        if peer is not None:
            row["peer"] = peer
            row["peer_value"] = peer_value
        row.update(extra)
        self.rows.append(row)
        return row

    def table(self):
        cols = ["case", "metric", "value", "unit", "peer", "peer_value"]
        cols += sorted({k for r in self.rows for k in r} - set(cols))
        cells = [[_fmt(r.get(c, "")) for c in cols] for r in self.rows]
        widths = [max([len(c)] + [len(row[i]) for row in cells]) for i, c in enumerate(cols)]
        lines = ["  ".join(c.ljust(w) for c, w in zip(cols, widths)),
                 "  ".join("-" * w for w in widths)]
        lines += ["  ".join(v.ljust(w) for v, w in zip(row, widths)) for row in cells]
        return "\n".join(lines)

    def write(self):
        RESULTS.mkdir(exist_ok=True)
        path = RESULTS / f"{self.name}.json"
        meta = {"benchmark": self.name, "host": platform.node(), "cpus": os.cpu_count(),
                "python": platform.python_version(),
                "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                "wall_s": round(time.time() - self.started, 3)}
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps({"meta": meta, "rows": self.rows}, indent=1) + "\n")
        tmp.replace(path)
        print(self.table())
        print(f"\nwrote {path.relative_to(RESULTS.parent.parent)}")
        return path


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)
