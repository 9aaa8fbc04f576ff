"""``python -m hydronet`` runs the command-line interface."""
import sys

from hydronet.cli.main import main

sys.exit(main())
