"""``durability <stage> [options]``: exit 0 on success, 2 on bad input, 1 on internal failure.

Errors are one line on stderr with no traceback unless ``--debug`` (docs/design.md, CLI).
"""

from __future__ import annotations

import argparse
import sys
import traceback
from collections.abc import Iterable, Sequence

from models.runtime.errors import InputError
from models.runtime.progress import set_quiet
from pipeline.commands import command_module, command_names, command_summary


class _Parser(argparse.ArgumentParser):
    """argparse exits 2 on a usage error already; keep its message to one line."""

    def error(self, message: str) -> None:  # type: ignore[override]
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser(commands: Iterable[str] | None = None) -> argparse.ArgumentParser:
    """The CLI's parser: every sub-command listed (name and help); the ``commands`` named
    (default: all) imported and given their arguments, the others left unimported (a call
    names one command, and its start-up then imports that command's code only)."""
    parser = _Parser(prog="durability", description=__doc__.splitlines()[0])
    parser.add_argument("--debug", action="store_true", help="show tracebacks")
    parser.add_argument("--quiet", action="store_true", help="no progress bars or summary lines")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    wanted = None if commands is None else set(commands)
    for name in command_names():
        help_text = command_summary(name)[0]
        p = sub.add_parser(name, help=help_text, description=help_text)
        if wanted is not None and name not in wanted:
            continue
        module = command_module(name)
        p.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help="show tracebacks"
        )
        p.add_argument(
            "--quiet",
            action="store_true",
            default=argparse.SUPPRESS,
            help="no progress bars or summary lines",
        )
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def _command_of(argv: Sequence[str]) -> list[str]:
    """The sub-command an argument list names: its first word that is not an option (the
    CLI's own options take no value), as a list of at most one name."""
    for a in argv:
        if not a.startswith("-"):
            return [a] if a in command_names() else []
    return []


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_of(argv))
    args = parser.parse_args(argv)
    set_quiet(args.quiet)
    try:
        return int(args._run(args) or 0)
    except InputError as exc:
        if args.debug:
            traceback.print_exc()
        print(f"durability {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"durability {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # internal failure: one line, exit 1
        if args.debug:
            traceback.print_exc()
        print(
            f"durability {args.command}: internal error: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return 1
