"""``python -m mairl``: the command line."""

from mairl.cli import main

raise SystemExit(main())
