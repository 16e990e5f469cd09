"""The ``seatopt`` command line (console script ``service.cli.main:main``), on click and rich.

Shared helpers (errors and exit codes, option types, JSON in and out, progress) are in
:mod:`service.cli.common`, CSV files and tables in :mod:`service.cli.tables`; each command
group has its own module (``model``, ``optimise``, ``doe``, ``comfort``, ``robust``,
``sweep``, ``study``, ``serve``, ``jobs``); :mod:`service.cli.main` assembles them, and
:mod:`service.cli.reference` writes the command reference of docs/cli.md from them.
"""
