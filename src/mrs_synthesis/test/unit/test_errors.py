"""Error messages: position, source line and caret."""

from mrs_synthesis.errors import ErrorCollector, FileError, Source, SpecError, SpecErrors


def test_spec_error_shows_line_and_caret():
    src = Source("main R1 {\n  gar { !CatchThief; }\n}\n", "specs/fig6.mrs")
    err = SpecError.at(src, src.span(2, 10, 2, 20), "undeclared proposition `CatchThief`")
    assert str(err) == ("specs/fig6.mrs:2:10: error: undeclared proposition `CatchThief`\n"
                        "      gar { !CatchThief; }\n"
                        "             ^~~~~~~~~~")


def test_errors_are_collected_and_sorted_by_position():
    src = Source("a\nb\nc\n", "f.mrs")
    errors = ErrorCollector(src)
    errors.add(src.span(3, 1), "third")
    errors.add(src.span(1, 1), "first")
    try:
        errors.raise_if_any()
    except SpecErrors as exc:
        assert [e.message for e in exc] == ["first", "third"]
        assert str(exc).startswith("f.mrs:1:1: error: first\n    a\n    ^\nf.mrs:3:1")
    else:
        raise AssertionError("no error raised")


def test_file_error_is_one_line():
    err = FileError("maps/home.yaml", "missing key 'resolution'")
    assert str(err) == "maps/home.yaml: error: missing key 'resolution'"
    assert "\n" not in str(err)


def test_missing_source_file_is_a_file_error(tmp_path):
    path = tmp_path / "nope.mrs"
    try:
        Source.read(path)
    except FileError as exc:
        assert str(exc) == f"{path}: error: no such file"
    else:
        raise AssertionError("no error raised")
