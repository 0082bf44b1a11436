"""The instruction-following agent of `spg do` (paper §5 "Adapting Learned Concepts", Q4).

reading (instruction -> sketch + constraints) -> grounding (sizes, slots, Z3, anchor, goal)
-> executors (PyBullet teleport or lattice) -> checker (every constraint on the final scene).
"""
