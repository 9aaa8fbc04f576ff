"""Command line: one module per group of commands (parse, call the API, print).

May import every stage; nothing imports it."""
from hydronet.cli.main import main

__all__ = ["main"]
