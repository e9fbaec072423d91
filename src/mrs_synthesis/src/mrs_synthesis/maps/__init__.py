"""Maps: map_server occupancy maps (`occupancy`) and the regions drawn on them."""

from __future__ import annotations
