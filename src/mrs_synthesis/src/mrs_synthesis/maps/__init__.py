"""Maps: map_server occupancy maps (`occupancy`) and the regions drawn on them."""
