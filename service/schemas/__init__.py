"""Pydantic request and response models of the HTTP API (SI units).

One module per resource (``model``, ``doe``, ``optimise``, ``comfort``,
``study``, ``robust``, ``sweep``, ``figures``, ``meta``), what they share in
``common`` (strict numbers, the value lists imported from :mod:`optim`, the
design inputs, problem details) and the job models in ``jobs``, which the
operation registry builds for its kinds. Schemas never import the operations.
"""
