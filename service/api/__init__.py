"""The HTTP layer: routes per resource (``routes/``), their dependencies
(``deps``), the request limits (``limits``), the spec's examples
(``examples``) and the HTTP half of problem details (``problems``).

Each route is a thin call into :mod:`service.operations`.
"""
