#!/usr/bin/env python3
"""Play a match of the whole graph (roboroos_bringup.match; --help). Run with the venv's python."""
import sys

from roboroos_bringup.match import main

if __name__ == '__main__':
    sys.exit(main())
