"""``python -m mumodel.numeric.cli``."""

from mumodel.numeric.cli import main

raise SystemExit(main())
