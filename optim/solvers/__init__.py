"""Solvers of the design problem: the NLP on IPOPT, the RSM QP, the GA and the dispatch.

Modules
-------
- ``multistart``: the IPOPT multistart core shared by the design NLP and the robust NLP
- ``nlp``: the physical design as a CasADi NLP on IPOPT
- ``qp``: the response-surface quadratic as a QP (cvxpy + Clarabel)
- ``ga``: the genetic-algorithm baseline (pymoo)
- ``baseline``: reference solvers used to check the others
- ``dispatch``: optimise(), one entry point choosing the method
"""
