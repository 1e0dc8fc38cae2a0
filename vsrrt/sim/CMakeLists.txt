# vsrrt_sim: written with the simulator
