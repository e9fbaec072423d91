"""The velocity commands of one robot through one gate, so that a navigator's last word is
a stop (issue 14: at shutdown a navigator published a non-zero command 25 us after its
zero, from the thread still running the goal).

`CommandGate(publish)`: `send(v, w)` publishes (v, w) [m/s, rad/s] while the gate is
open, a non-finite component as a stop; `close()` publishes (0, 0) once and shuts the
gate, and nothing passes after it. Both hold one lock, so a `send` from the goal's thread
comes before the closing zero or not at all.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable


class CommandGate:
    def __init__(self, publish: Callable[[float, float], object]) -> None:
        self._publish = publish
        self._lock = threading.Lock()
        self.closed = False

    def send(self, v: float, w: float) -> bool:
        """Publish (v, w) unless the gate is closed; returns whether it was published."""
        v, w = float(v), float(w)
        if not (math.isfinite(v) and math.isfinite(w)):
            v = w = 0.0
        with self._lock:
            if self.closed:
                return False
            self._publish(v, w)
            return True

    def close(self, *_reason: object) -> None:
        """Publish the last command, a stop, and let nothing pass any more."""
        with self._lock:
            if self.closed:
                return
            self.closed = True
            self._publish(0.0, 0.0)
