#!/usr/bin/env python3
"""Play a match with the PC and each robot on a host of its own (roboroos_bringup.hosts_match;
--help). Root only; run with the venv's python: scripts/hosts.py [options] -- <match.py args>."""
import sys

from roboroos_bringup.hosts_match import main

if __name__ == '__main__':
    sys.exit(main())
