"""``python -m popecs.docs``: build the documentation site."""
import sys

from popecs.docs import main

sys.exit(main())
