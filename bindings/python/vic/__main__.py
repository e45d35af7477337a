"""`python -m vic ...` is the `vic` command."""
import sys

from ._cli import main

sys.exit(main())
