# Locomotion heuristics (thesis Appendix C) and their parameter files.
LIB_SRCS += lib/src/heuristics/heuristics.cpp lib/src/heuristics/heuristic_params.cpp
