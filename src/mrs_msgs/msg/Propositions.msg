# Truth values of named propositions of one robot at one instant.
#   /R/sensors  the robot's own sensor readings (simulator scenario or a real driver)
#   /R/props    what the robot's executor publishes, latched: its outputs (actions), its
#               region and its automaton state; other robots read these as inputs `R.p`,
#               and the simulator applies the actions' effects.
std_msgs/Header header
string robot        # the robot these propositions belong to, e.g. "R1"
string[] names      # proposition names as declared in the robot's spec, e.g. "Pick"
bool[] values       # values[i] is the truth value of names[i]; same length as names
string region       # the robot's region (of its automaton state); "" if it does not move;
                    # under fast/slow semantics the region it was last sensed inside
bool inside         # fast/slow: sensed inside `region` now (false: at its border, leaving);
                    # true otherwise
string target_region  # fast/slow: the region the robot is commanded to (= region when it
                    # stays); under synchronous semantics = region, or "" when not set
int32 state         # automaton state id; -1 when the message does not come from an executor
