"""Reading slugsin exports back in the export tests: a line evaluated as slugs reads it, and
the sections of a file."""


def slugs_value(line, now, nxt):
    """A slugsin line evaluated as slugs reads it (prefix, primes, `$` memory, `?` recall)."""
    tokens = iter(line.split())

    def rec(memory):
        t = next(tokens)
        if t == "!":
            return not rec(memory)
        if t in ("&", "|", "^"):
            a, b = rec(memory), rec(memory)
            return {"&": a and b, "|": a or b, "^": a != b}[t]
        if t in ("0", "1"):
            return t == "1"
        if t == "$":
            cells = []
            for _ in range(int(next(tokens))):
                cells.append(rec(cells))
            return cells[-1]
        if t == "?":
            return memory[int(next(tokens))]
        return nxt[t[:-1]] if t.endswith("'") else now[t]

    value = rec([])
    assert next(tokens, None) is None, line
    return value


def slugsin_sections(text):
    """{section name: its lines} of a slugsin text, comments and blank lines left out."""
    sections, current = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("["):
            current = sections.setdefault(line[1:-1], [])
        else:
            current.append(line)
    return sections


# the game parts and the slugsin sections they are written to
SLUGS_PARTS = {"env_init": "ENV_INIT", "sys_init": "SYS_INIT", "env_safety": "ENV_TRANS",
               "sys_safety": "SYS_TRANS", "env_justice": "ENV_LIVENESS", "sys_justice": "SYS_LIVENESS"}
