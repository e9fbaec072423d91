"""Fuzzing every input reader of the workspace with mutated real input files.

Each case is a real input file (a seed) with one to four mutations (a byte changed, a span
deleted or repeated thousands of times, a token from the reader's list inserted, a number
replaced by a huge or non-finite one, thousands of brackets around a span, a line from
another seed), or one of the reader's bombs (a billion-laughs YAML document, JSON nested
100,000 deep, an image header that claims 10^10 pixels, ...). A case is read in a forked
worker with a memory cap and a wall-time limit, and ends as one of

- ``accepted``: the reader returned;
- ``rejected``: the project's error (`MrsError`), whose text names the file;
- ``unnamed``: the project's error without the file's name in it;
- ``crash``: any other exception (a traceback), or the worker died (a signal, the memory
  cap);
- ``hang``: the case used more CPU time than the limit, or five times as much wall time
  (the worker is killed and replaced); CPU time, so that a loaded machine does not turn a
  slow case into a hang.

Cases are numbered and generated from (seed, reader, number), so a run is reproducible and a
finding can be regenerated with `case_bytes`. `test_fuzz.py` runs a few hundred cases per
reader; `bench/run fuzz N` runs N across all readers and reports per reader.
"""

import collections
import io
import json
import multiprocessing
import os
import random
import re
import resource
import shutil
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass, field
from multiprocessing.connection import wait
from pathlib import Path

ROOT = Path(__file__).resolve().parents[4]          # the workspace
OUTCOMES = ("accepted", "rejected", "unnamed", "crash", "hang")


# --- readers ------------------------------------------------------------------------------

@dataclass
class Reader:
    """One reader under test.

    `files(dir)` writes the case directory's template (the seeds and what they refer to)
    and returns nothing; `seeds` are the names of the template files that get mutated;
    `load(dir, name)` reads the case (file `name` of `dir`) as the tool would.
    `must_accept`: the reader recovers from bad input itself (the runner's automaton
    cache), so the project's error counts as a crash too.
    """

    name: str
    seeds: tuple
    files: object
    load: object
    tokens: tuple = ()
    pairs: tuple = ()
    bombs: tuple = ()
    must_accept: bool = False
    _template: dict = field(default=None, repr=False)

    def template(self, directory):
        """The template files {relative name: bytes}, written once into `directory`."""
        if self._template is None:
            os.makedirs(directory, exist_ok=True)
            self.files(directory)
            self._template = {}
            for path in sorted(Path(directory).rglob("*")):
                if path.is_file():
                    self._template[str(path.relative_to(directory))] = path.read_bytes()
        return self._template


def _copy(*sources):
    """A `files` function copying `sources` ((name, path) pairs) into the case directory."""
    def files(directory):
        for name, src in sources:
            target = Path(directory) / name
            target.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(src, bytes):
                target.write_bytes(src)
            else:
                shutil.copyfile(src, target)
    return files


SYN = ROOT / "src" / "mrs_synthesis" / "test" / "data"
SIM = ROOT / "src" / "mrs_sim_bridge" / "test" / "data"
EXE = ROOT / "src" / "mrs_executor" / "test" / "data"
ROOMS = SYN / "spec" / "maps"

STRUCTURED = b"""# a counter and a flag (slugs' structured format)
[INPUT]
req
level: 0...5

[OUTPUT]
grant
count: 2...9

[ENV_INIT]
!req
level = 0

[SYS_INIT]
!grant & count = 2

[ENV_TRANS]
level' <= level + 1 | level' = 0
(req & !grant) -> req'

[SYS_TRANS]
req' -> grant'
count' = count + 1 | count' = 2
[level' > 3] -> !grant'

[ENV_LIVENESS]
!req

[SYS_LIVENESS]
grant
count = 9
"""

def _regions_for(map_name):
    text = (ROOMS / "rooms.regions.yaml").read_text()
    return re.sub(r"(?m)^map: .*$", f"map: {map_name}", text).encode()


def _map_yaml(image):
    text = (ROOMS / "rooms.yaml").read_text()
    return re.sub(r"(?m)^image: .*$", f"image: {image}", text).encode()


def _png(path):
    from PIL import Image
    out = io.BytesIO()
    with Image.open(path) as img:
        img.save(out, format="PNG")
    return out.getvalue()


def _load_games(directory, name):
    from mrs_synthesis.inputs import load_games
    return load_games(os.path.join(directory, name))


def _load_world(directory, name):
    from mrs_synthesis.maps.world import load_world
    return load_world(os.path.join(directory, name))


def _load_world_of(map_name):
    def load(directory, _name):
        return _load_world(directory, map_name)
    return load


def _load_scenario(directory, name):
    from mrs_sim_bridge.scenario import load_scenario
    return load_scenario(os.path.join(directory, name))


def _read_automaton(directory, name):
    from mrs_synthesis.automaton import read_automaton
    return read_automaton(os.path.join(directory, name))


def _load_automaton(directory, name):
    from mrs_executor.automaton import load_automaton
    return load_automaton(os.path.join(directory, name), robots=("R1", "R2"))


def _fig2_automata(directory):
    """fig2.mrs and its automata as the mission runner caches them (automata/)."""
    from mrs_mission.synth import synthesize
    shutil.copyfile(ROOT / "specs" / "paper" / "fig2.mrs", os.path.join(directory, "fig2.mrs"))
    synthesize(os.path.join(directory, "fig2.mrs"), os.path.join(directory, "automata"))


def _mission_cache(directory, _name):
    """What the runner does with its cache: reuse the automata or synthesize again; the
    automata it hands on must then be good."""
    from mrs_executor.automaton import load_automaton
    from mrs_mission.synth import synthesize
    result = synthesize(os.path.join(directory, "fig2.mrs"), os.path.join(directory, "automata"))
    for robot, path in result.automata().items():
        try:
            load_automaton(path, robot=robot)
        except Exception as exc:
            raise AssertionError(f"the runner hands on a bad automaton: {exc}") from None
    return result


def _automata_files(directory):
    _fig2_automata(directory)
    shutil.copyfile(EXE / "yard.automaton.json", os.path.join(directory, "yard.automaton.json"))


# Tokens every reader gets: huge, negative and non-finite numbers, bad bytes, brackets.
GENERIC = (
    "9" * 5000, "9" * 19, "-1", "0", "-0", "1e308", "-1e308", "1e-300", "1e400", "nan", "NaN",
    ".nan", ".inf", "-.inf", "inf", "Infinity", "\x00", "\xff\xfe", "\xc3\x28", "\u202e",
    "\U0001F600", "\t", "\r", "\r\n", "\n\n", '"', "'", "\\", "//", "/*", "*/", "#", "{", "}",
    "[", "]", "(", ")", ",", ";", ":", "99999999", "-99999999999999999999", "true", "false",
    "null", "~", "&", "*", "!", "?", "$", "@", "%", "=", " ", "x" * 5000,
)
YAML_TOKENS = (
    "!!int x", "!!float x", "!!int " + "9" * 5000, "!!python/object:os.system ''", "!!binary =",
    "!!timestamp x", "!!set {a}", "!!omap [a]", "!!str", "!!bool 3", "!!null x", "!foo ",
    "&a ", "*a", "*nope", "<<: *a", "<<: 3", "? ", "- ", ": ", "%YAML 1.1\n", "%TAG ! x\n",
    "---\n", "\n...\n", "|\n", ">\n", "[a, [b, {c: d}]]", "{a: 1, a: 2}", "? [1]\n: 2",
    "\n- - - - x", "'" + "a" * 100, '"\\x"',
)
YAML_BOMBS = (
    lambda: b'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n' + b"".join(
        b"%s: &%s [%s]\n" % (chr(98 + i).encode(), chr(98 + i).encode(),
                             b",".join([b"*" + chr(97 + i).encode()] * 9)) for i in range(9)),
    lambda: b"robots: &r\n  R1: *r\n",
    lambda: b"a: &a [*a, *a]\nrobots: *a\n",
    lambda: b"[" * 100000 + b"]" * 100000,
    lambda: b"{a: " * 20000 + b"1" + b"}" * 20000,
    lambda: b"".join(b"  " * i + b"- \n" for i in range(3000)),
    lambda: b"a: " + b"9" * 100000 + b"\n",
    lambda: b"seed: !!int " + b"9" * 10000 + b"\n",
    lambda: b"\xff\xfe\x00a",
)
JSON_TOKENS = ("[" * 3000, "]" * 3000, '{"a": ' * 3000, "9" * 5000, "1e400", "-1e400", "-1",
               "1.5", "null", '"x"', "[1]", "{}", "[]", "true", '{"x": 1}', '[["!"]]')
JSON_BOMBS = (
    lambda: b"[" * 100000 + b"]" * 100000,
    lambda: b'{"a":' * 100000 + b"1" + b"}" * 100000,
    lambda: b"9" * 10000,
    lambda: b"\xff\xfe{}",
)


def _image_bombs():
    import struct
    import zlib

    def png(width, height, body=b""):
        def chunk(kind, data):
            return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(body)) + chunk(b"IEND", b""))
    return (
        lambda: png(100000, 100000),
        lambda: png(20000, 20000, b"\x00" * 1000),
        lambda: png(60, 20)[:40],
        lambda: png(60, 20, b"\x00" * 10),
        lambda: b"P5\n99999 99999\n255\n" + b"\x00" * 100,
        lambda: b"P5\n60 20\n255\n" + b"\x00" * 10,
        lambda: b"P5\n60 20\n0\n" + b"\x00" * 1200,
        lambda: b"P5\n0 0\n255\n",
        lambda: b"GIF89a" + b"\xff" * 20,
        lambda: b"BM" + b"\xff" * 60,
    )


def readers():
    """Every reader under test, by name."""
    from mrs_synthesis.errors import MrsError  # noqa: F401  (imported before the fork)
    tlsf = SYN / "tlsf" / "features.tlsf"
    out = [
        Reader("mrs", ("fig2.mrs", "spec/rooms.mrs"),
               _copy(("fig2.mrs", ROOT / "specs" / "paper" / "fig2.mrs"),
                     ("spec/rooms.mrs", SYN / "spec" / "golden" / "rooms.mrs"),
                     ("maps/rooms.yaml", ROOMS / "rooms.yaml"),
                     ("maps/rooms.pgm", ROOMS / "rooms.pgm"),
                     ("maps/rooms.regions.yaml", ROOMS / "rooms.regions.yaml")),
               _load_games,
               tokens=("main", "env", "sys", "asm", "gar", "map", "R2.", "GF ", " U ", " W ", " R ",
                       "->", "<->", "&&", "||", "!" * 3000, "X " * 3000, "a && " * 3000,
                       "G(" * 3000, "F " * 3000, '"' + "x" * 300 + '"', '"/dev/zero"'),
               pairs=(("(", ")"), ("{", "}"))),
        Reader("tlsf", ("features.tlsf", "arbiter.tlsf"),
               _copy(("features.tlsf", tlsf), ("arbiter.tlsf", ROOT / "specs" / "tlsf" / "arbiter.tlsf")),
               _load_games,
               tokens=("X[99999999] ", "G[0:99999999] ", "F[0:99999999] ", "X[!] ", "X[" + "9" * 5000 + "]",
                       "&&[i IN {0 .. 99999999}] ", "{0 .. 99999999}", "{0, 2 .. 99999999}",
                       "n = 99999999;", "n = " + "9" * 5000 + ";", "f(x) = f(x);", "f(x) = f(x + 1);",
                       "SIZEOF ", "MIN ", "MAX ", "|", " .. ", "(+)", "(*)", "(-)", " IN ",
                       "otherwise", "enum ", " U ", " W ", " R ", "<->", "->", "||", "&&",
                       "!" * 3000, "X " * 3000, "a && " * 3000, "r[99999999];", "r[n * n * n * n];",
                       "x * x * x * x", "+[i IN {0 .. 9999}] i", "G[0:9999] ", "X[9999] "),
               pairs=(("(", ")"), ("{", "}"), ("[", "]"))),
        Reader("slugsin", ("memory.slugsin", "iros_toggle.slugsin", "follow.slugsin"),
               _copy(*((n, SYN / "solver" / n) for n in ("memory.slugsin", "iros_toggle.slugsin",
                                                          "follow.slugsin"))),
               _load_games,
               tokens=("! " * 5000, "& a " * 5000, "| a " * 5000, "$ 99999999 ", "? 99999999 ",
                       "$ " + "9" * 5000, "$ 3 ", "? 0 ", "[INPUT]\n", "[OUTPUT]\n", "[SYS_TRANS]\n",
                       "[OUTPUT_S]\n", "[ENV_LIVENESS]\n", "'", "^ ", "$ 2 & ? 0 ? 0 ")),
        Reader("structuredslugs", ("counter.structuredslugs",),
               _copy(("counter.structuredslugs", STRUCTURED)), _load_games,
               tokens=("(" * 5000, "!" * 5000, "~" * 5000, "X " * 3000, "x: 0...99999999999999999999",
                       "x: 0..." + "9" * 5000, "count + " * 3000, "+ 1", "= " + "9" * 5000,
                       "<= 99999999999999999999999999", "next(", "a & " * 3000, "-->", "<-->",
                       "\\/", "/\\", "level' + level'", "count: 0...1"),
               pairs=(("(", ")"), ("[", "]"))),
        Reader("map", ("case.yaml",),
               _copy(("case.yaml", _map_yaml("rooms.pgm")), ("rooms.pgm", ROOMS / "rooms.pgm"),
                     ("case.regions.yaml", _regions_for("case.yaml"))),
               _load_world,
               tokens=YAML_TOKENS + ("resolution: .nan", "resolution: 1e-300", "resolution: 1e300",
                                     "origin: [.nan, 0, 0]", "origin: [1e308, 1e308, 3]",
                                     "image: /dev/null", "image: .", "image: case.yaml",
                                     "mode: raw", "mode: scale", "negate: 1", "free_thresh: .nan",
                                     "occupied_thresh: 1e-300"),
               bombs=YAML_BOMBS),
        Reader("image", ("rooms.pgm", "rooms.png"),
               _copy(("case.yaml", _map_yaml("rooms.pgm")), ("rooms.pgm", ROOMS / "rooms.pgm"),
                     ("case.regions.yaml", _regions_for("case.yaml")),
                     ("png.yaml", _map_yaml("rooms.png")), ("rooms.png", _png(ROOMS / "rooms.pgm")),
                     ("png.regions.yaml", _regions_for("png.yaml"))),
               lambda d, name: _load_world(d, "case.yaml" if name.endswith(".pgm") else "png.yaml"),
               tokens=("P5\n", "P2\n", "99999 99999\n", "65535\n", "0\n", "\x89PNG\r\n\x1a\n", "IHDR",
                       "IDAT", "IEND", "\xff" * 64, "\x00" * 64),
               bombs=_image_bombs()),
        Reader("regions", ("case.regions.yaml",),
               _copy(("case.regions.yaml", _regions_for("rooms.yaml")), ("rooms.yaml", ROOMS / "rooms.yaml"),
                     ("rooms.pgm", ROOMS / "rooms.pgm")),
               _load_world,
               tokens=YAML_TOKENS + ("[.nan, 0.0]", "[1e308, 1e308]", "[-1e308, 1e308]", "[1e-300, 0]",
                                     "robot_radius: .nan", "robot_radius: 1e300", "robot_radius: 1e-300",
                                     "name: [A]", "name: {a: 1}", "polygon: 3", "map: /dev/null",
                                     "[[0, 0], [1e300, 0], [1e300, 1e300], [0, 1e300]]"),
               bombs=YAML_BOMBS),
        Reader("scenario", ("rooms.scenario.yaml", "box.scenario.yaml"),
               _copy(*((n, SIM / n) for n in ("rooms.scenario.yaml", "rooms.regions.yaml", "rooms.yaml",
                                              "rooms.pgm", "box.scenario.yaml", "box.yaml", "box.pgm"))),
               _load_scenario,
               tokens=YAML_TOKENS + ("[1e308, 1e308, 0]", "[.nan, 0, 0]", "[1e308, 0]", "[[1, 2]]",
                                     "radius: 1e308", "radius: 1e-300", "within: 1e308",
                                     "seed: " + "9" * 5000,
                                     "seed: 99999999999999999999", "robot: [R1]", "name: [a]",
                                     "type: [waste, {a: 1}]", "region: [Gate]", "near: [R1]",
                                     "robot_in: {a: b}", "do: [pick]", "fires: [x]", "held: [1]",
                                     "appear_at: 1e308", "speed: 1e-300", "distance: 1e308",
                                     "path: [[1e308, 1e308]]", "to: [1e308, 0]", "{robot: R1}"),
               bombs=YAML_BOMBS),
        Reader("automaton", ("automata/R1.automaton.json", "automata/R2.automaton.json",
                             "yard.automaton.json"),
               _automata_files, _read_automaton, tokens=JSON_TOKENS, bombs=JSON_BOMBS),
        Reader("executor_automaton", ("automata/R1.automaton.json", "automata/R2.automaton.json",
                                      "yard.automaton.json"),
               _automata_files, _load_automaton,
               tokens=JSON_TOKENS + ('["X", ["X", "act1"]]', '["&&"]', '["!", "a", "b"]',
                                     '{"kind": "safety"}', '"R9.act2"', '"R1.act1"'),
               bombs=JSON_BOMBS + (_deep_expr_bomb,)),
        Reader("mission_cache", ("automata/R1.automaton.json", "automata/synthesis.json"),
               _fig2_automata, _mission_cache, tokens=JSON_TOKENS, bombs=JSON_BOMBS,
               must_accept=True),
    ]
    return {r.name: r for r in out}


def _deep_expr_bomb():
    """yard.automaton.json with an assumption `expr` nested 20,000 deep."""
    doc = json.loads((EXE / "yard.automaton.json").read_text())
    doc["assumptions"] = [{"kind": "safety", "text": "t", "location": "x:1:1", "formula": "f",
                           "expr": "@"}]
    text = json.dumps(doc)
    return text.replace('"@"', '["!", ' * 20000 + '"Waste"' + "]" * 20000).encode()


# --- mutations ----------------------------------------------------------------------------

_NUMBER = re.compile(rb"-?[0-9]+(?:\.[0-9]+)?(?:e-?[0-9]+)?")
NUMBERS = (b"9" * 5000, b"99999999", b"99999999999999999999", b"-1", b"0", b"1e308", b"-1e308",
           b"1e-300", b"1e400", b".nan", b"nan", b".inf", b"-.inf", b"inf", b"0.0", b"-0")


def _span(rng, data, most=64):
    if not data:
        return 0, 0
    i = rng.randrange(len(data))
    return i, min(len(data), i + rng.randint(1, most))


def _flip(rng, data, reader, seeds):
    if not data:
        return bytes([rng.randrange(256)])
    i = rng.randrange(len(data))
    return data[:i] + bytes([rng.randrange(256)]) + data[i + 1:]


def _insert_char(rng, data, reader, seeds):
    i = rng.randint(0, len(data))
    return data[:i] + bytes([rng.randrange(32, 127)]) + data[i:]


def _delete(rng, data, reader, seeds):
    i, j = _span(rng, data)
    return data[:i] + data[j:]


def _repeat(rng, data, reader, seeds):
    i, j = _span(rng, data, 32)
    times = rng.choice((2, 3, 16, 300, 5000))
    return data[:i] + data[i:j] * times + data[j:]


def _token(rng, data, reader, seeds):
    token = rng.choice(GENERIC + reader.tokens).encode("utf-8", "surrogateescape")
    if rng.random() < 0.5:          # at a word boundary: where a parser expects a token
        spots = [m.end() for m in re.finditer(rb"[\s,;:(\[{]", data)] or [0]
        i = rng.choice(spots)
    else:
        i = rng.randint(0, len(data))
    return data[:i] + token + data[i:]


def _number(rng, data, reader, seeds):
    found = list(_NUMBER.finditer(data))
    if not found:
        return _token(rng, data, reader, seeds)
    m = rng.choice(found)
    return data[:m.start()] + rng.choice(NUMBERS) + data[m.end():]


def _nest(rng, data, reader, seeds):
    if not reader.pairs:
        return _repeat(rng, data, reader, seeds)
    opener, closer = rng.choice(reader.pairs)
    depth = rng.choice((50, 500, 5000))
    i = rng.randint(0, len(data))
    j = rng.randint(i, min(len(data), i + 80))
    return data[:i] + opener.encode() * depth + data[i:j] + closer.encode() * depth + data[j:]


def _splice(rng, data, reader, seeds):
    lines = data.split(b"\n")
    other = rng.choice(seeds).split(b"\n")
    i = rng.randrange(len(lines))
    lines[i] = rng.choice(other)
    return b"\n".join(lines)


def _truncate(rng, data, reader, seeds):
    return data[:rng.randint(0, len(data))]


def _line_repeat(rng, data, reader, seeds):
    lines = data.split(b"\n")
    i = rng.randrange(len(lines))
    lines[i:i + 1] = [lines[i]] * rng.choice((2, 50, 3000))
    return b"\n".join(lines)


MUTATIONS = (_flip, _flip, _insert_char, _delete, _repeat, _token, _token, _token, _number,
             _number, _nest, _splice, _truncate, _line_repeat)
BOMB_SHARE = 0.04            # of the cases: a bomb of the reader instead of a mutated seed
MAX_CASE_BYTES = 4 << 20


def case_bytes(reader, seed, index, template):
    """(file name, bytes) of case `index` of `reader` (deterministic in seed and index)."""
    rng = random.Random(f"{seed}/{reader.name}/{index}")
    seeds = [template[name] for name in reader.seeds]
    name = rng.choice(reader.seeds)
    if reader.bombs and rng.random() < BOMB_SHARE:
        return name, rng.choice(reader.bombs)()
    data = template[name]
    for _ in range(rng.choice((1, 1, 2, 2, 3, 4))):
        data = rng.choice(MUTATIONS)(rng, data, reader, seeds)
        if len(data) > MAX_CASE_BYTES:
            data = data[:MAX_CASE_BYTES]
    return name, data


# --- one case -----------------------------------------------------------------------------

def signature(exc):
    """`Type at file:line` of the innermost frame of the workspace in the traceback."""
    frames = traceback.extract_tb(exc.__traceback__)
    ours = [f for f in frames if str(ROOT / "src") in f.filename] or frames
    where = f"{os.path.relpath(ours[-1].filename, ROOT)}:{ours[-1].lineno}" if ours else "?"
    return f"{type(exc).__name__} at {where}: {str(exc)[:120]}"


_NAMED = re.compile(r"\S[^\n]*?(?::\d+:\d+)?: error: ")    # `path[:line:col]: error: ...`


def run_case(reader, directory, name, data):
    """(outcome, detail) of reading `data` as file `name` of the case directory (the other
    files as in the template)."""
    from mrs_synthesis.errors import MrsError
    template = reader.template(directory)
    for rel in (template if reader.must_accept else reader.seeds):   # what a case may change
        path = Path(directory) / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(template[rel])
    (Path(directory) / name).write_bytes(data)
    try:
        reader.load(directory, name)
    except MrsError as exc:
        text = str(exc)
        first = text.splitlines()[0] if text else ""
        if reader.must_accept:
            return "crash", f"MrsError (the reader should recover): {first[:160]}"
        if not _NAMED.match(first) or first.startswith("error: "):   # names no file
            return "unnamed", first[:200]
        return "rejected", first[:200]
    except BaseException as exc:        # noqa: B036 (what the fuzzer is looking for)
        if isinstance(exc, KeyboardInterrupt):
            raise
        return "crash", signature(exc)
    return "accepted", ""


# --- forked workers -----------------------------------------------------------------------

def _worker(conn, table, seed, memory, crash_dir):
    """Serve cases until told to stop: receive (reader, index), send the outcome."""
    if memory:
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        limit = _virtual_size() + memory
        if hard == resource.RLIM_INFINITY or limit < hard:
            resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    import logging
    import warnings
    logging.disable(logging.CRITICAL)
    warnings.simplefilter("ignore")
    base = tempfile.mkdtemp(prefix="fuzz_")
    try:
        while True:
            job = conn.recv()
            if job is None:
                return
            name, index = job
            reader = table[name]
            directory = os.path.join(base, name)
            template = reader.template(directory)
            case, data = case_bytes(reader, seed, index, template)
            t0 = time.process_time()
            outcome, detail = run_case(reader, directory, case, data)
            if outcome in ("crash", "unnamed") and crash_dir:
                _save(crash_dir, name, index, case, data)
            conn.send((name, index, outcome, detail, time.process_time() - t0))
    finally:
        shutil.rmtree(base, ignore_errors=True)


def _cpu_seconds(pid):
    """User and system CPU time [s] of process `pid` (0 when it is gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _virtual_size():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[0]) * resource.getpagesize()


def _save(crash_dir, reader, index, case, data):
    os.makedirs(crash_dir, exist_ok=True)
    base = os.path.basename(case)
    with open(os.path.join(crash_dir, f"{reader}-{index}-{base}"), "wb") as f:
        f.write(data)


@dataclass
class ReaderResult:
    """What one reader did with its cases."""
    reader: str
    counts: collections.Counter = field(default_factory=collections.Counter)
    findings: dict = field(default_factory=dict)    # signature -> [case numbers]
    slowest: float = 0.0                            # [s] CPU of the slowest case
    slowest_case: int = -1
    cpu: float = 0.0                                # [s] CPU of all cases

    @property
    def cases(self):
        return sum(self.counts.values())

    def add(self, index, outcome, detail, seconds=0.0):
        self.counts[outcome] += 1
        self.cpu += seconds
        if outcome in ("crash", "hang", "unnamed"):
            self.findings.setdefault(f"{outcome}: {detail}", []).append(index)
        if seconds > self.slowest:
            self.slowest, self.slowest_case = seconds, index


class _Slot:
    def __init__(self, ctx, table, seed, memory, crash_dir):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker, args=(child, table, seed, memory, crash_dir),
                                daemon=True)
        self.proc.start()
        child.close()
        self.job = None
        self.started = 0.0

    def send(self, job):
        self.job = job
        self.started = time.monotonic()
        self.cpu_start = _cpu_seconds(self.proc.pid)
        self.conn.send(job)

    def over(self, timeout):
        """Whether the case under way has used more than `timeout` CPU seconds (or five
        times as many wall seconds)."""
        cpu = _cpu_seconds(self.proc.pid) - self.cpu_start
        return cpu > timeout or time.monotonic() - self.started > 5 * timeout

    def kill(self):
        self.proc.kill()
        self.proc.join()
        self.conn.close()


def fuzz(names=None, cases=200, seed=0, workers=2, timeout=20.0, memory=2 << 30, crash_dir=None,
         progress=None, table=None):
    """Run `cases` cases of each reader in `names` (default all of `table`, by default
    `readers()`); {reader: ReaderResult}.

    `workers` forked processes read the cases, each with `memory` bytes of address space
    beyond its start; a case using more than `timeout` CPU seconds (or five times as many
    wall seconds) is a hang (its worker is killed and replaced). The inputs of crashes and
    hangs are written to `crash_dir` when given. `progress(done, total)` is called now and
    then.
    """
    table = readers() if table is None else table
    names = list(table) if names is None else list(names)
    scratch = tempfile.mkdtemp(prefix="fuzz_")
    templates = {name: dict(table[name].template(os.path.join(scratch, name))) for name in names}
    for name in names:          # each worker writes its own (paths differ); this failed early
        table[name]._template = None
    ctx = multiprocessing.get_context("fork")
    jobs = collections.deque((name, i) for i in range(cases) for name in names)
    total = len(jobs)
    results = {name: ReaderResult(name) for name in names}
    slots = [_Slot(ctx, table, seed, memory, crash_dir) for _ in range(max(1, workers))]
    done = 0
    try:
        for slot in slots:
            if jobs:
                slot.send(jobs.popleft())
        while any(s.job is not None for s in slots):
            busy = [s for s in slots if s.job is not None]
            ready = wait([s.conn for s in busy] + [s.proc.sentinel for s in busy], timeout=0.5)
            for i, slot in enumerate(slots):
                if slot.job is None:
                    continue
                name, index = slot.job
                finished = None
                if slot.conn in ready:
                    try:
                        finished = slot.conn.recv()
                    except EOFError:
                        finished = None
                if finished is not None:
                    _, _, outcome, detail, seconds = finished
                    results[name].add(index, outcome, detail, seconds)
                elif slot.proc.sentinel in ready or not slot.proc.is_alive():
                    slot.proc.join()
                    code = slot.proc.exitcode
                    results[name].add(index, "crash", f"worker died (exit status {code})")
                    slot.kill()
                    slots[i] = slot = _Slot(ctx, table, seed, memory, crash_dir)
                elif slot.over(timeout):
                    results[name].add(index, "hang", f"over {timeout:g} s")
                    if crash_dir:
                        _save(crash_dir, name, index, *case_bytes(table[name], seed, index,
                                                                  templates[name]))
                    slot.kill()
                    slots[i] = slot = _Slot(ctx, table, seed, memory, crash_dir)
                else:
                    continue
                done += 1
                slot.job = None
                if jobs:
                    slot.send(jobs.popleft())
                if progress and done % 200 == 0:
                    progress(done, total)
    finally:
        for slot in slots:
            try:
                slot.conn.send(None)
            except OSError:
                pass
            slot.proc.join(2)
            if slot.proc.is_alive():
                slot.kill()
        shutil.rmtree(scratch, ignore_errors=True)
    return results


def table_lines(results):
    """The per-reader table: cases, accepted, rejected, unnamed, crashes, hangs, slowest."""
    head = f"{'reader':<20} {'cases':>7} {'accepted':>9} {'rejected':>9} {'unnamed':>8} " \
           f"{'crashes':>8} {'hangs':>6} {'mean [ms]':>10} {'slowest [s]':>12}"
    lines = [head, "-" * len(head)]
    for r in results.values():
        c = r.counts
        mean = 1000 * r.cpu / max(1, r.cases - c["hang"])
        lines.append(f"{r.reader:<20} {r.cases:>7} {c['accepted']:>9} {c['rejected']:>9} "
                     f"{c['unnamed']:>8} {c['crash']:>8} {c['hang']:>6} {mean:>10.1f} "
                     f"{r.slowest:>12.3f}")
    return lines


if __name__ == "__main__":          # python fuzz_readers.py [CASES] [READER...]
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    res = fuzz(sys.argv[2:] or None, n, crash_dir="/tmp/fuzz_crashes",
               progress=lambda d, t: print(f"{d}/{t}", file=sys.stderr, flush=True))
    print("\n".join(table_lines(res)))
    for r in res.values():
        for sig, idx in sorted(r.findings.items(), key=lambda kv: -len(kv[1])):
            print(f"{r.reader}: {len(idx)} x {sig} (cases {idx[:5]})")
