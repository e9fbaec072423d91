"""The SYNTCOMP GR(1) corpus through the TLSF reader: per family, how many instances parse,
yield a GR(1) game, or are explained as not GR(1); and the reader's speed (CPU seconds per
file and throughput, for the originals and SyFCo's expanded basic-format instances).

`bench/run tlsf_corpus [BENCH_DIR]`; the corpus is ../shared/bench/tlsf by default.
"""

import collections
import csv
import sys
import time
from pathlib import Path

from common import Results

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.tlsf import load_source
from mrs_synthesis.tlsf.syntax import parse_tlsf


def corpus_dir():
    if len(sys.argv) > 1:
        return Path(sys.argv[1])
    for candidate in (Path(__file__).resolve().parents[1].parent / "shared" / "bench",
                      Path("/work/shared/bench")):
        if (candidate / "tlsf" / "manifest.csv").is_file():
            return candidate / "tlsf"
    raise SystemExit("no corpus: give the directory holding tlsf/manifest.csv")


def main():
    root = corpus_dir()
    rows = list(csv.DictReader(open(root / "manifest.csv")))
    results = Results("tlsf_corpus")
    counts = collections.defaultdict(collections.Counter)
    timing = collections.defaultdict(lambda: [0.0, 0.0, 0])    # kind -> [parse s, load s, bytes]
    done = set()
    for row in rows:
        fam = row["file"].split("__")[0]
        for kind in ("original", "expanded"):
            rel = row["file"] if kind == "original" else row["expanded_file"]
            if rel in done:
                continue
            done.add(rel)
            source = Source.read(root / rel)
            t = time.process_time()
            parse_tlsf(source)
            parsed = time.process_time() - t
            t = time.process_time()
            spec = load_source(source)
            loaded = time.process_time() - t
            timing[kind][0] += parsed
            timing[kind][1] += loaded
            timing[kind][2] += len(source.text)
            counts[fam][f"{kind}s parsed"] += 1
            if kind == "expanded":
                try:
                    game = spec.game
                    counts[fam]["games"] += 1
                    counts[fam]["games with notes"] += bool(game.notes)
                except SpecErrors:
                    counts[fam]["not GR(1), explained"] += 1
    for fam in sorted(counts):
        for metric, n in sorted(counts[fam].items()):
            results.add(fam, metric, n, "instances" if "original" not in metric else "files")
    total = collections.Counter()
    for c in counts.values():
        total.update(c)
    for metric, n in sorted(total.items()):
        results.add("all", metric, n, "instances" if "original" not in metric else "files")
    for kind, (parse_s, load_s, size) in sorted(timing.items()):
        results.add(f"{kind} files", "parse CPU", round(parse_s, 3), "s")
        results.add(f"{kind} files", "parse + evaluate CPU", round(load_s, 3), "s")
        results.add(f"{kind} files", "parse throughput", round(size / parse_s / 1e3, 1), "kB/s")
    results.write()


if __name__ == "__main__":
    main()
