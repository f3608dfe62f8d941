"""``python -m engine`` runs the ``manip`` command line."""

from .cli import main

raise SystemExit(main())
