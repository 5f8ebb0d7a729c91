#!/usr/bin/env python3
"""A tournament of arena matches on Dask (roboroos_arena.tournament_cli; --help). Run with the
venv's python."""
import sys

from roboroos_arena.tournament_cli import main

if __name__ == '__main__':
    sys.exit(main())
