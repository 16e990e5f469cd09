"""The design problem: constraints, objectives, the problem object and solve results.

Modules
-------
- ``constraints``: geometric, manufacturability and model-validity constraints and bounds
- ``objectives``: the objective kinds (transmissibility, band peak, ride comfort)
- ``design_problem``: DesignProblem, a design space with its objective and constraints
- ``result``: SolveResult, every solver's explicit result with its status
- ``catalogue``: the named problems the study and the benchmarks solve
"""
