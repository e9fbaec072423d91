"""The bounds of `mrs_synthesis.limits`, reader by reader: each input beyond one is the
project's error at its position (a table: bad input, message fragment, line, column), never
a traceback, a RecursionError or a hang; and inputs within them still read."""

import struct
import zlib

import pytest

from mrs_synthesis.errors import FileError, Source, SpecErrors
from mrs_synthesis.files import TextFileError, load_json, load_yaml, read_bytes
from mrs_synthesis.limits import MAX_NESTING
from mrs_synthesis.logic.formula import And, nesting_depth
from mrs_synthesis.maps.occupancy import load_map
from mrs_synthesis.maps.world import load_world
from mrs_synthesis.slugsin import parse_slugsin
from mrs_synthesis.structuredslugs import parse_structuredslugs
from mrs_synthesis.tlsf import load_source


def _main(body, glob=""):
    return (f'INFO {{ TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }}\n'
            f"GLOBAL {{ {glob} }}\nMAIN {{\n{body}\n}}\n")


def _g(formula, glob="", signals="INPUTS { r; } OUTPUTS { g; }"):
    return _main(f"{signals} GUARANTEE {{ {formula}; }}", glob)


# GUARANTEE's first formula starts at line 4, column 57 of _g's text.
COL = len("INPUTS { r; } OUTPUTS { g; } GUARANTEE { ") + 1

TLSF_ERRORS = [
    (_g("X[1234567890123456789] g"), "a number of 19 digits; numbers have at most 18", 4, COL + 2),
    (_g("X[99999999] g"), "X[99999999]: at most 200 steps are supported", 4, COL + 2),
    (_g("G[0:99999999] g"), "the range ends at step 99999999; at most 200 steps", 4, COL + 2),
    (_g("F[3:99999999] g"), "the range ends at step 99999999", 4, COL + 2),
    (_g("!" * 300 + "g"), "expression nested too deeply (more than 200 levels)", 4, COL + 200),
    (_g("(g -> " * 300 + "g" + ")" * 300), "expression nested too deeply", 4, None),
    (_g("g == {" * 300 + "1" + "}" * 300), "expression nested too deeply", 4, None),
    (_g("f(1)", "DEFINITIONS { f(x) = f(x); }"),
     "the evaluation nests more than 1000 levels deep here (a recursive definition that does "
     "not end?)", 2, 31),
    (_g("f(1)", "DEFINITIONS { f(x) = g && f(x + 1); }"), "the evaluation nests more than 1000", 2, None),
    (_g("|{0, 1 .. 99999999}| == 3"), "a set of 100000000 elements; at most 100000", 4, COL + 1),
    (_main("INPUTS { r[n]; } OUTPUTS { g; }", "PARAMETERS { n = 99999999; }"),
     "bus `r` has size 99999999; at most 4096 bits", 4, 12),
    (_g("&&[i IN {0, 1 .. 99999}] (r -> X g || g && r)"), "the evaluation takes more than 500000 steps",
     4, None),
    (_g("1000000000 * 1000000000 * 10 == 0 || g"), "the result is out of range", 4, COL),
    (_g("f(64) == 0 || g", "DEFINITIONS { f(x) = x <= 0 : 1  otherwise : 10 * f(x - 1); }"),
     "the result is out of range", 2, None),
    (_g("X[150] X[150] g"), "the formula nests 301 levels deep once evaluated; at most 200", 4, COL),
]


@pytest.mark.parametrize("text,fragment,line,col", TLSF_ERRORS)
def test_tlsf_beyond_a_bound_is_an_error_at_its_position(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        load_source(Source(text, "e.tlsf"))
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert err.span.line == line and col in (None, err.span.col), str(err)
    assert str(err).startswith(f"e.tlsf:{err.span.line}:{err.span.col}: error: "), str(err)


def test_tlsf_within_the_bounds_reads():
    # a flat chain of 3000 conjuncts and a deep-but-allowed nesting both read
    spec = load_source(Source(_g(" && ".join(["(r -> X g)"] * 3000)), "e.tlsf"))
    assert len(spec.sections["GUARANTEE"]) == 3000
    deep = load_source(Source(_g("X[199] g"), "e.tlsf")).sections["GUARANTEE"][0].formula
    assert nesting_depth(deep) == 200
    fact = load_source(Source(_g("f(19) == 121645100408832000 && g",
                                 "DEFINITIONS { f(x) = x <= 1 : 1  otherwise : x * f(x - 1); }"),
                              "e.tlsf"))
    assert str(fact.sections["GUARANTEE"][0].formula) == "g"


def test_a_tlsf_parameter_override_out_of_range_is_an_error():
    with pytest.raises(SpecErrors, match="-P n=10000000000000000000: parameter values lie between"):
        load_source(Source(_main("OUTPUTS { g; }", "PARAMETERS { n = 1; }"), "e.tlsf"), {"n": 10 ** 19})


HEAD = "[INPUT]\nr\n[OUTPUT]\ng\n[SYS_TRANS]\n"
BOMB = "$ 60 g' " + " ".join(f"& ? {k} ? {k}" for k in range(59))
SLUGSIN_ERRORS = [
    (HEAD + "$ 1234567890123456789 g'\n", "a number of 19 digits; numbers have at most 18", 6, 3),
    (HEAD + "! " * 301 + "g'\n", "the formula nests 303 levels deep; at most 200", 6, 1),
    (HEAD + BOMB + "\n", "nodes written out as a tree (its shared parts repeated); at most 10000000", 6, 1),
]


@pytest.mark.parametrize("text,fragment,line,col", SLUGSIN_ERRORS)
def test_slugsin_beyond_a_bound_is_an_error_at_its_line(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        parse_slugsin(text, "e.slugsin")
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert (err.span.line, err.span.col) == (line, col), str(err)


def test_slugsin_chains_are_one_level_whatever_their_length():
    game = parse_slugsin(HEAD + "& r " * 20000 + "g'\n", "e.slugsin")
    f = game.sys_safety[0].formula
    assert isinstance(f, And) and len(f.args) == 20001 and nesting_depth(f) == 3
    memory = parse_slugsin(HEAD + "$ 3 g' & ? 0 r ! ? 1\n", "e.slugsin").sys_safety[0].formula
    assert str(memory) == "!(X g && r)"


STRUCTURED = "[INPUT]\nr\nx: 0...7\n[OUTPUT]\ng\n[SYS_TRANS]\n"
STRUCTURED_ERRORS = [
    ("[INPUT]\nx: 0...1234567890123456789\n", "a number of 19 digits; numbers have at most 18", 2, 1),
    (STRUCTURED + "x' = 1234567890123456789\n", "a number of 19 digits", 7, 6),
    (STRUCTURED + "(" * 300 + "g'" + ")" * 300 + "\n", "formula nested too deeply (more than 200 levels)",
     7, 201),
    (STRUCTURED + "!" * 300 + "g'\n", "formula nested too deeply", 7, 201),
    (STRUCTURED + "x' = " + " + ".join(["x"] * 40) + "\n", "a sum of more than 32 terms", 7, None),
    (STRUCTURED + "x' = " + " + ".join(["x"] * 30) + "\n", "nodes written out as a tree", 7, 1),
]


@pytest.mark.parametrize("text,fragment,line,col", STRUCTURED_ERRORS)
def test_structuredslugs_beyond_a_bound_is_an_error_at_its_position(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        parse_structuredslugs(text, "e.structuredslugs")
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert err.span.line == line and col in (None, err.span.col), str(err)


def test_a_bound_is_kept_within_pythons_default_recursion_limit():
    assert MAX_NESTING == 200          # the probes of issue 14: 200 levels run end to end


# --- YAML and JSON files ----------------------------------------------------------------

LAUGHS = 'a: &a ["l","l","l","l","l","l","l","l","l"]\n' + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(9))
YAML_ERRORS = [
    (b"a: 1\nb: \xff\n", "not UTF-8 text (byte 0xff)", 2, 4),
    (b"a: !!int x\n", "cannot read this int value", 1, 4),
    (b"a: !!float x\n", "cannot read this float value", 1, 4),
    (b"a: !!int " + b"9" * 5000 + b"\n", "an integer of 5000 digits; at most 18 are read", 1, 4),
    (b"a: 1234567890123456789\n", "an integer of 19 digits; at most 18 are read", 1, 4),
    (b"a: !!python/object:os.system x\n", "not valid YAML: could not determine a constructor", 1, 4),
    (LAUGHS.encode(), "aliases expand the document to more than 100000 nodes", None, None),
    (b"robots: &r\n  R1: *r\n", "an alias refers to the node that contains it", 1, 9),
    (b"[" * 200 + b"]" * 200, "nested more than 100 levels deep", 1, 101),
    (b"a: 1\x07\n", "not valid YAML: the character U+0007 is not allowed", 1, 5),
    (b"a: [1, 2\n", "not valid YAML", 2, 1),
]


@pytest.mark.parametrize("data,fragment,line,col", YAML_ERRORS)
def test_yaml_files_are_read_safely(tmp_path, data, fragment, line, col):
    path = tmp_path / "f.yaml"
    path.write_bytes(data)
    with pytest.raises(TextFileError) as info:
        load_yaml(path)
    err = info.value
    assert fragment in str(err), str(err)
    assert "\n" not in str(err)
    if line is not None:
        assert (err.line, err.col) == (line, col), str(err)
        assert str(err).startswith(f"{path}:{line}:{col}: error: "), str(err)


def test_yaml_aliases_within_the_bound_are_fine(tmp_path):
    path = tmp_path / "f.yaml"
    path.write_text("s: &s {type: waste}\nsensors: [{object: *s}, {object: *s}]\n")
    doc, node = load_yaml(path)
    assert doc["sensors"] == [{"object": {"type": "waste"}}] * 2 and node is not None


JSON_ERRORS = [
    ('{"id": 1234567890123456789}', "a number of 19 digits; at most 18 are read"),
    ('{"id": NaN}', "NaN is not a JSON number"),
    ("[" * 100000 + "]" * 100000, "nested too deeply"),
    ('{"id": 1e999999}', None),                   # a float Python reads as inf: the reader's business
    ("{", "not JSON: Expecting property name enclosed in double quotes at line 1 column 2"),
]


@pytest.mark.parametrize("text,fragment", JSON_ERRORS)
def test_json_files_are_read_safely(tmp_path, text, fragment):
    path = tmp_path / "f.json"
    path.write_text(text)
    if fragment is None:
        assert load_json(path) == {"id": float("inf")}
        return
    with pytest.raises(FileError) as info:
        load_json(path)
    assert str(info.value).startswith(f"{path}: error: ") and fragment in str(info.value), str(info.value)


def test_a_file_beyond_the_size_bound_is_refused(tmp_path):
    path = tmp_path / "big.txt"
    path.write_bytes(b"x" * 11)
    with pytest.raises(TextFileError, match="the file has 11 bytes; at most 10 are read"):
        read_bytes(path, limit=10)
    with pytest.raises(TextFileError, match="a directory, not a file"):
        read_bytes(tmp_path)


# --- maps -----------------------------------------------------------------------------------

MAP = "image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n" \
      "free_thresh: 0.196\n"
PGM = b"P5\n20 10\n255\n" + b"\xfe" * 200


def _png(width, height, body=b""):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(body)) + chunk(b"IEND", b""))


MAP_ERRORS = [
    (MAP.replace("0.1\n", ".nan\n"), PGM, "'resolution' must be a finite number, got nan"),
    (MAP.replace("0.1\n", ".inf\n"), PGM, "'resolution' must be a finite number, got inf"),
    (MAP.replace("0.1\n", "1.0e-300\n"), PGM, "'resolution' must lie between 0.0001 and 1000 m per cell"),
    (MAP.replace("[0.0, 0.0, 0.0]", "[1.0e+308, 0.0, 0.0]"), PGM, "'origin' coordinates must lie within"),
    (MAP.replace("[0.0, 0.0, 0.0]", "[.nan, 0.0, 0.0]"), PGM, "'origin' must be a finite number"),
    (MAP, _png(100000, 100000), "a map has 1 to 16777216 cells"),        # PIL: a bomb
    (MAP, _png(5000, 5000, b"\x00" * 100), "has 5000 x 5000 pixels; a map has 1 to 16777216 cells"),
    (MAP, _png(20, 10)[:40], "cannot read image"),
    (MAP, b"P5\n20 10\n0\n" + b"\x00" * 200, "cannot read image"),
    (MAP, b"P5\n99999 99999\n255\n", "a map has 1 to 16777216 cells"),
    (MAP.replace("m.pgm", "."), PGM, "is not a regular file"),
    ("image: m.pgm\nresolution: 0.1\n" + "origin: " + "[" * 150 + "]" * 150, PGM,
     "nested more than 100 levels deep at line 3, column 108"),     # the mapping is level 1
    (MAP + "mode: [raw]\n", PGM, "unknown mode ['raw']"),
]


@pytest.mark.parametrize("text,image,fragment", MAP_ERRORS)
def test_bad_maps_are_one_line_naming_the_file(tmp_path, text, image, fragment):
    (tmp_path / "m.yaml").write_text(text)
    (tmp_path / "m.pgm").write_bytes(image)
    with pytest.raises(FileError) as info:
        load_map(tmp_path / "m.yaml")
    message = str(info.value)
    assert message.startswith(f"{tmp_path / 'm.yaml'}: error: ") and "\n" not in message, message
    assert fragment in message, message


REGIONS = "map: m.yaml\nregions:\n  - name: A\n    polygon: {poly}\n  - name: B\n" \
          "    polygon: [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]\n"
SQUARE = "[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]"
REGION_ERRORS = [
    (REGIONS.format(poly="[[.nan, 0.0], [1.0, 0.0], [1.0, 1.0]]"), "polygon must be a list of at least 3"),
    (REGIONS.format(poly="[[1.0e+308, 0.0], [1.0, 0.0], [1.0, 1.0]]"), "each coordinate within +-1e+07"),
    (REGIONS.format(poly=SQUARE).replace("name: A", "name: [A]"), "name ['A'] is not an identifier"),
    ("map: m.yaml\nrobot_radius: .inf\n" + REGIONS.format(poly=SQUARE)[len("map: m.yaml\n"):],
     "'robot_radius' must be a positive number of metres, got inf"),
    ("map: m.yaml\nregions:\n" + "".join(f"  - name: R{i}\n    polygon: {SQUARE}\n" for i in range(257)),
     "257 regions; at most 256 are supported"),
    (REGIONS.format(poly="[[-1.0e+6, -1.0e+6], [1.0e+6, -1.0e+6], [1.0e+6, 1.0e+6], [-1.0e+6, 1.0e+6]]"),
     "regions 'A' and 'B' overlap"),              # checked on the map only, quickly
]


@pytest.mark.parametrize("text,fragment", REGION_ERRORS)
def test_bad_regions_are_one_line_naming_the_file(tmp_path, text, fragment):
    (tmp_path / "m.yaml").write_text(MAP)
    (tmp_path / "m.pgm").write_bytes(PGM)
    (tmp_path / "m.regions.yaml").write_text(text)
    with pytest.raises(FileError) as info:
        load_world(tmp_path / "m.regions.yaml")
    message = str(info.value)
    assert message.startswith(f"{tmp_path / 'm.regions.yaml'}: error: ") and "\n" not in message, message
    assert fragment in message, message


@pytest.mark.parametrize("regions, fragment", [
    (LAUGHS.replace("a: &a", "map: m.yaml\nregions: []\na: &a"), "aliases expand the document"),
    ("map: m.yaml\nregions:\n  - name: !!int x\n", "cannot read this int value"),
    ("map: m.yaml\nregions: " + "[" * 5000 + "]" * 5000 + "\n", "nested more than 100 levels deep"),
])
def test_maps_check_exits_2_with_one_line(tmp_path, regions, fragment):
    import subprocess
    import sys
    (tmp_path / "m.yaml").write_text(MAP)
    (tmp_path / "m.pgm").write_bytes(PGM)
    (tmp_path / "m.regions.yaml").write_text(regions)
    proc = subprocess.run([sys.executable, "-m", "mrs_synthesis.maps", "check", str(tmp_path / "m.yaml")],
                          capture_output=True, text=True, timeout=60)
    assert (proc.returncode, proc.stdout) == (2, ""), proc
    assert proc.stderr.startswith(f"{tmp_path / 'm.regions.yaml'}: error: ") and fragment in proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
