#!/usr/bin/env python3
"""Write docs/foxglove_layout.json, the Foxglove layout of the live view and a match's MCAP
(roboroos_bringup.foxglove_layout). Run with the venv's python after changing the channels."""
import sys
from pathlib import Path

from roboroos_bringup.foxglove_layout import layout_json

PATH = Path(__file__).resolve().parents[1] / 'docs' / 'foxglove_layout.json'

if __name__ == '__main__':
    PATH.write_text(layout_json())
    print(f'wrote {PATH}')
    sys.exit(0)
