# Ground truth of the simulated robot (vsrrt ros-sim, /vsrrt_sim/ground_truth/contacts): every robot-world
# contact since the simulator started, cumulative; a scorer takes differences between two messages.
Header header
uint32 records             # contact records: contact points summed over physics steps
uint32 steps_in_contact    # physics steps with at least one contact
string[] robot_links       # one entry per (robot link, other) pair, in order of first contact
string[] others            # what it touched: an object, table, table_leg or floor
uint32[] pair_records      # the pair's records
float64[] max_penetration  # the pair's deepest penetration [m]
