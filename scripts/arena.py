#!/usr/bin/env python3
"""Play a match in simulated time (roboroos_arena.cli; --help). Run with the venv's python."""
import sys

from roboroos_arena.cli import main

if __name__ == '__main__':
    sys.exit(main())
