"""mrs_synthesis: from multi-robot specifications to verified GR(1) strategies.

Layers, each importing only from those before it: syntax (`logic`, the spec languages),
the GR(1) game (`game`), solving, strategies, exports, and the `cli`. No ROS anywhere.
"""

from __future__ import annotations

__version__ = "0.1.0"
