"""``python -m ship_sim.cli``: the ``ship-sim`` command line."""
import sys

from ship_sim.cli.main import main

sys.exit(main())
