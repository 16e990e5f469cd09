"""``python -m service.cli``: the ``seatopt`` command."""

from .main import main

raise SystemExit(main())
