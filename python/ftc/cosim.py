"""``python -m ftc.cosim SCENARIO.toml --out DIR [--controller NAME]`` and ``--study --out DIR``.

Use ``ftc.cosim(...)`` from Python; this module is the command line (see ``ftc._cosim``).
"""

from ._cosim_cli import main

if __name__ == "__main__":
    raise SystemExit(main())
