"""Design of experiments: designs, response surfaces, Taguchi analysis and their evaluation.

Modules
-------
- ``designs``: factorial, central composite, Box-Behnken and orthogonal-array designs
- ``rsm``: quadratic response surfaces with ANOVA and fit statistics
- ``taguchi``: signal-to-noise ratios and the Taguchi analysis of means and variance
- ``experiments``: a design evaluated on the model into responses
"""
