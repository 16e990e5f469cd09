"""The operations of the API: each converts its request schema, makes its ``optim``
call(s) and converts the result back.

The synchronous routes and the job workers run the same functions, so a job's
result is the body the synchronous operation would have returned. One module
per resource (``model``, ``doe``, ``optimise``, ``comfort``, ``study``,
``robust``, ``sweep``, ``figures``); :mod:`service.operations.inputs` holds
what they share; the kinds of job are registered in
:mod:`service.operations.registry`, whose :func:`run` the workers call.
"""

from service.operations.registry import JOB_KINDS, JOBS, prepare, run

__all__ = ["JOBS", "JOB_KINDS", "prepare", "run"]
