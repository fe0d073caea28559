"""`python -m popecs` runs the popecs command line."""
import sys

from popecs.cli import main

sys.exit(main())
