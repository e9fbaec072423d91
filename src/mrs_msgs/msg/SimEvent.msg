# A change of the simulated world (/sim/events): an object appeared, moved, disappeared,
# or an action of a robot changed it.
std_msgs/Header header
string kind          # appeared | moved | disappeared | picked | dropped | delivered | fetched | caught | ...
string object        # the object's id from the scenario, e.g. "waste1"
string object_type   # waste | mail | thief | ...
string robot         # the robot whose action caused it; "" for scenario-driven changes
string region        # the region where it happened; "" when in none
geometry_msgs/Point position   # map frame [m]
string detail        # free text for the report
