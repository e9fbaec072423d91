# What a robot's executor is doing (/R/status).
std_msgs/Header header
string robot

uint8 IDLE=0         # in a state, nothing to do until an input changes
uint8 NAVIGATING=1   # moving to the region of the next state (Algorithm 2)
uint8 ACTING=2       # executing the actions of the next state: a bound action has to answer
uint8 WAITING=3      # inputs missing, stale, or invalid under the `wait` policy
uint8 HALTED=4       # stopped for good: invalid input under the `halt` policy, or an error
uint8 phase

int32 state          # current automaton state id; -1 before the initial state is chosen
int32 goal           # the state's goal index (which system justice it pursues)
string region        # the state's region; "" for a robot that does not move (fast/slow:
                     # the region it is sensed in)
string target_region # fast/slow: the region the state commands; "" otherwise
int32 from_state     # the last transition, from_state -> to_state (-1 when none yet)
int32 to_state
string trigger       # what caused the last step, e.g. "input Waste=true", "navigation done"
string[] input_names # the inputs seen at the last step
bool[] input_values
string[] waiting_for # inputs with no message yet or gone stale
string error         # "" when all is well
string assumption            # the environment assumption the inputs break, as written
string assumption_location   # its path:line:col in the spec
