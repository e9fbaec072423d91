"""The README's Executor section: its ~actions example is a valid binding parameter."""

import re
from pathlib import Path

import yaml

from mrs_executor.handlers import BindingSpec, parse_bindings

README = Path(__file__).resolve().parents[4] / "docs" / "executor.md"


def test_actions_example_parses():
    text = README.read_text(encoding="utf-8")
    section = text[text.index("\n## Executor\n"):]
    block = re.search(r"```yaml\n(.*?)```", section, re.S).group(1)
    got = parse_bindings(yaml.safe_load(block), ["Pick", "Alarm"])
    assert got == {"Pick": BindingSpec("Pick", "service", "/R1/pick/set", 3.0),
                   "Alarm": BindingSpec("Alarm", "topic", "/R1/alarm", 5.0)}, got
