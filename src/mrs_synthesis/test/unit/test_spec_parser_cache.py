"""The .mrs parser's LALR tables come from a per-user cache: written once, reused, rebuilt
when the file is damaged, never needed (an unusable cache folder only costs time)."""

import os
import subprocess
import sys

PARSE = ("from mrs_synthesis.spec import loads_mrs; "
         "print(loads_mrs('main R { sys { a; } gar { GF a; } }').robots[0].name)")


def run(cache):
    env = dict(os.environ, MRS_CACHE_DIR=str(cache))
    return subprocess.run([sys.executable, "-c", PARSE], capture_output=True, text=True,
                          timeout=120, env=env)


def test_the_tables_are_cached_reused_and_rebuilt_when_damaged(tmp_path):
    cache = tmp_path / "cache"
    first = run(cache)
    assert (first.returncode, first.stdout, first.stderr) == (0, "R\n", ""), first
    (pickle,) = [p for p in cache.iterdir()]
    assert pickle.name.startswith("mrs-lark-") and pickle.suffix == ".pickle", pickle
    stamp = pickle.stat().st_mtime_ns
    again = run(cache)
    assert again.stdout == "R\n" and pickle.stat().st_mtime_ns == stamp     # read, not written
    pickle.write_bytes(b"\x80\x04 not a pickle")
    damaged = run(cache)
    assert (damaged.returncode, damaged.stdout, damaged.stderr) == (0, "R\n", ""), damaged
    assert not pickle.read_bytes().startswith(b"\x80\x04 not") and sorted(cache.iterdir()) == [pickle]


def test_an_unusable_cache_folder_only_costs_time(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    got = run(blocker / "cache")
    assert (got.returncode, got.stdout, got.stderr) == (0, "R\n", ""), got
