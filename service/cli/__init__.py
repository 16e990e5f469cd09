"""The ``seatopt`` command line (console script ``service.cli.main:main``).

Shared helpers are in :mod:`service.cli.common`; each command group has its own
module (``model``, ``optimise``, ``study``, ``robust``, ``sweep``, ``serve``,
``jobs``); :mod:`service.cli.main` builds the parser from them.
"""
