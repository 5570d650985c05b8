"""The ``sdps`` command-line tool.

Exit codes: 0 success, 1 a simulation that could not finish, 2 bad input
(an invalid value, key or file, or an output folder in use by another run),
3 the results could not be written (a full disk: ``--resume`` finishes the run),
130 interrupted. Errors print one clear line, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence

import sdps
from sdps.commands import MODULES
from sdps.montecarlo import OutputWriteError

EXIT_OK = 0
EXIT_SIMULATION = 1
EXIT_BAD_INPUT = 2
EXIT_OUTPUT = 3

EXIT_CODES = """exit codes:
  0    success
  1    a simulation could not finish
  2    bad input (an invalid value, key or file), or an output folder in use by another run
  3    the results could not be written (disk full, I/O error); --resume finishes the run
  130  interrupted"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sdps",
        description="Six Degree-of-freedom Performance Simulator for hybrid sounding rockets.",
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"sdps {sdps.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return EXIT_OK
    try:
        return func(args)
    except OutputWriteError as exc:
        print(f"sdps: error: {exc}", file=sys.stderr)
        return EXIT_OUTPUT
    except (sdps.InputError, sdps.FileFormatError) as exc:
        print(f"sdps: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except sdps.SimulationError as exc:
        print(f"sdps: simulation failed: {exc}", file=sys.stderr)
        return EXIT_SIMULATION
    except OSError as exc:
        print(f"sdps: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("sdps: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
