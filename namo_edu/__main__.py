"""``python -m namo_edu`` runs the ``namo-edu`` command line."""

from .cli import main

raise SystemExit(main())
