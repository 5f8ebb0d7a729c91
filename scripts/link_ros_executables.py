#!/usr/bin/env python3
"""Give the venv the layout `ros2 run` expects, for packages installed with `pip install -e`.

pip puts console scripts in <venv>/bin and, for an editable install, skips setup.py's data_files;
ROS looks for <prefix>/lib/<pkg>/<exe>, finds packages through the ament index under
AMENT_PREFIX_PATH and reads share/<pkg>/. This script, for each package source directory:
- writes the ament marker share/ament_index/resource_index/packages/<pkg>;
- links share/<pkg>/package.xml and share/<pkg>/config to the sources (so edits need no reinstall);
- links every console-script entry point into <venv>/lib/<pkg>/;
and adds a .pth file that sets AMENT_PREFIX_PATH to the venv when it is unset, so the venv's python
needs no environment set-up.

Usage: link_ros_executables.py SRC_DIR [SRC_DIR ...]   (run with the venv's python)
"""
import sys
from importlib import metadata
from pathlib import Path

PTH_NAME = 'roboroos_ament_prefix.pth'
PTH_LINE = "import os, sys; os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)\n"


def replace_link(link: Path, target: Path) -> None:
    if link.is_symlink() or link.is_file():
        link.unlink()
    link.symlink_to(target.resolve())


def install_share(prefix: Path, source: Path) -> None:
    package = source.name
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / package
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text('')
    share = prefix / 'share' / package
    share.mkdir(parents=True, exist_ok=True)
    replace_link(share / 'package.xml', source / 'package.xml')
    if (source / 'config').is_dir():
        replace_link(share / 'config', source / 'config')


def link_executables(prefix: Path, package: str) -> list[str]:
    lib_dir = prefix / 'lib' / package
    lib_dir.mkdir(parents=True, exist_ok=True)
    for stale in lib_dir.iterdir():
        if stale.is_symlink():
            stale.unlink()
    names = []
    for entry in metadata.distribution(package).entry_points.select(group='console_scripts'):
        target = prefix / 'bin' / entry.name
        if not target.is_file():
            raise SystemExit(f'{package}: console script {target} missing after install')
        (lib_dir / entry.name).symlink_to(target)
        names.append(entry.name)
    return names


def main() -> None:
    prefix = Path(sys.prefix)
    for source in map(Path, sys.argv[1:]):
        package = source.name
        install_share(prefix, source)
        names = link_executables(prefix, package)
        print(f'{package}: lib/{package}/ <- {", ".join(names) or "(no executables)"}')
    site_packages = Path(next(p for p in sys.path if p.endswith('site-packages')))
    (site_packages / PTH_NAME).write_text(PTH_LINE)
    print(f'{site_packages / PTH_NAME}: AMENT_PREFIX_PATH defaults to {prefix}')


if __name__ == '__main__':
    main()
