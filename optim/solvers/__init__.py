"""Solvers of the design problem: the NLP on IPOPT, the RSM QP, the GA and the dispatch.

Modules
-------
- ``nlp``: the physical design as a CasADi NLP on IPOPT, with the shared multistart core
- ``qp``: the response-surface quadratic as a QP (cvxpy + Clarabel)
- ``ga``: the genetic-algorithm baseline (pymoo)
- ``baseline``: reference solvers used to check the others
- ``dispatch``: optimise(), one entry point choosing the method
"""
