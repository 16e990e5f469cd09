"""``python -m service.cli``: the ``seatopt`` command."""

from service.cli.main import main

raise SystemExit(main())
