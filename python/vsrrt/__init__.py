"""vsrrt: perception -> RRT planning -> visual servoing of a robot arm, simulated in MuJoCo.

The stages of the C++ library on numpy arrays (docs/PYTHON.md). Every function gives the answer the
command-line tool gives for the same input; bad input raises vsrrt.Error (a ValueError).
"""
from ._vsrrt import *  # noqa: F401,F403
from ._vsrrt import Error, data_dir  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]
