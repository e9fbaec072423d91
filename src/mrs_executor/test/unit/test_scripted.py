"""The scripted proposition source: validation and playback."""

import pytest

from mrs_executor.scripted import ScriptError, ScriptPlayer, parse_script

SCRIPT = [
    {"t": 0.0, "values": {"Waste": False, "Thief": False}},
    {"t": 0.5, "values": {"Waste": True}},
    {"t": 1.0, "values": {"Waste": False, "Thief": True}},
]


def test_playback_changes_at_the_scripted_times():
    player = ScriptPlayer(parse_script(SCRIPT))
    assert player.advance(0.0) == ({"Waste": False, "Thief": False}, True)
    assert player.advance(0.4) == ({"Waste": False, "Thief": False}, False)
    assert player.advance(0.5) == ({"Waste": True, "Thief": False}, True)
    assert not player.finished
    assert player.advance(5.0) == ({"Waste": False, "Thief": True}, True)
    assert player.finished


@pytest.mark.parametrize("doc, fragment", [
    ([], "non-empty list"),
    ([{"t": 0, "vals": {"a": True}}], "step 1: expected the keys t and values"),
    ([{"t": -1, "values": {"a": True}}], "step 1: t must be a number"),
    ([{"t": 1, "values": {"a": True}}, {"t": 0.5, "values": {"a": False}}], "step 2: t=0.5 is earlier"),
    ([{"t": 0, "values": {"a": 1}}], "is not a name: true/false pair"),
    ([{"t": 0, "values": {"a": True}}, {"t": 1, "values": {"b": True}}],
     "step 2: b not given a value in step 1"),
])
def test_bad_scripts_are_rejected_with_the_step(doc, fragment):
    with pytest.raises(ScriptError) as info:
        parse_script(doc)
    assert fragment in str(info.value), str(info.value)
