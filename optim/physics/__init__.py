"""The seat-occupant-vehicle physics: components, the 7-DOF model and its responses.

Modules
-------
- ``cushion``: the re-entrant honeycomb cushion (l = m, d, L, t -> k2c, c2c)
- ``isolator``: the double-diamond quasi-zero-stiffness isolator (l_d, k, theta -> k1, c1)
- ``model``: the 7-DOF mass, stiffness and damping matrices and the state space
- ``design``: a design vector, its presets' fixed parameters and the component parameters
- ``presets``: the named parameter sets (study, literature) and fitted variants
- ``tree``: the chain recursion for transmissibility ratios (numpy and CasADi)
- ``kernel``: the same recursion in real arithmetic, compiled by numba
- ``compiled``: batch evaluation through the kernel, with a numpy fallback
- ``response``: frequency responses, transmissibility, peaks and modes
- ``timedomain``: time responses to road, bump and sine inputs
- ``evaluate``: one design evaluated into a report of its responses
- ``calibrate``: identification of model parameters against the study's tables
"""
