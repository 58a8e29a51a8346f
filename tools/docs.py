"""Rewrite the generated blocks of the docs pages from the code, or check that they are current.

``python tools/docs.py`` rewrites every generated block in place; ``python tools/docs.py
--check`` changes nothing and exits 1 with one sentence naming the stale pages.  A block sits
between two marker comments and is never edited by hand::

    <!-- BEGIN generated: parameters -->
    ...
    <!-- END generated: parameters -->

The blocks:

- ``parameters`` in ``docs/ros.md``: the parameter table, from ``ship_sim.config.PARAMETERS``;
- ``usage ship-sim`` and ``usage ship-sim COMMAND`` in ``docs/cli.md``: the ``--help`` text of
  ``ship-sim`` and of each subcommand, from ``ship_sim.cli.main.build_parser()``, formatted at
  a fixed width so that the text does not depend on the terminal (argparse's layout does depend
  on the Python version: generate with the project's Python 3.11).

A block the code asks for but the page lacks is appended at the end of the page; a block the
code no longer has is removed.
"""
from __future__ import annotations

import argparse
import os
import pathlib
import re
import sys
from typing import Callable, Optional, Sequence

from ship_sim.cli.main import build_parser
from ship_sim.config import PARAMETERS

ROOT = pathlib.Path(__file__).resolve().parents[1]
HELP_COLUMNS = 100   # argparse wraps at the terminal width minus 2; fix it for the docs
BLOCK = re.compile(r'<!-- BEGIN generated: (?P<name>[^>]*?) -->\n(?P<body>.*?)'
                   r'<!-- END generated: (?P=name) -->\n?', re.DOTALL)


def parameter_table() -> str:
    """The parameter table (Markdown), one row per entry of ``PARAMETERS``."""
    rows = ['| parameter | type | default | unit | range | change | description |',
            '|---|---|---|---|---|---|---|']
    for spec in PARAMETERS:
        default = spec.coerce(spec.default)
        if spec.kind == 'double_array':
            default = '[' + ', '.join(f'{value:g}' for value in default) + ']'
        elif spec.kind == 'string':
            default = f"'{default}'"
        elif spec.kind == 'bool':
            default = str(default).lower()
        limits = ', '.join(spec.choices) if spec.choices else spec.describe_range()
        change = 'read-only' if spec.read_only else 'live'
        description = spec.description.replace('|', '/')
        rows.append(f'| `{spec.name}` | {spec.kind} | {default} | {spec.unit} | {limits} | '
                    f'{change} | {description} |')
    return '\n'.join(rows)


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    # argparse has no public accessor for the subparsers of a parser.
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def usage_texts() -> dict[str, str]:
    """``ship-sim --help`` and every ``ship-sim COMMAND --help``, keyed by the command line."""
    saved = os.environ.get('COLUMNS')
    os.environ['COLUMNS'] = str(HELP_COLUMNS)
    try:
        parser = build_parser()
        texts = {parser.prog: parser.format_help()}
        for name, subparser in _subcommands(parser).items():
            texts[f'{parser.prog} {name}'] = subparser.format_help()
    finally:
        if saved is None:
            del os.environ['COLUMNS']
        else:
            os.environ['COLUMNS'] = saved
    return {command: '\n'.join(line.rstrip() for line in text.strip('\n').splitlines())
            for command, text in texts.items()}


def generated_blocks() -> dict[str, dict[str, str]]:
    """Page (relative to the repository) -> block name -> the block's Markdown, from the code."""
    usage = {f'usage {command}': f'```text\n{text}\n```'
             for command, text in usage_texts().items()}
    return {'docs/ros.md': {'parameters': parameter_table()}, 'docs/cli.md': usage}


def _block(name: str, body: str) -> str:
    return f'<!-- BEGIN generated: {name} -->\n{body}\n<!-- END generated: {name} -->\n'


def render(text: str, blocks: dict[str, str]) -> str:
    """``text`` with every generated block set to ``blocks``: missing ones appended, unknown
    ones removed."""
    found: set[str] = set()

    def replace(match: re.Match) -> str:
        name = match.group('name')
        found.add(name)
        return _block(name, blocks[name]) if name in blocks else ''

    text = BLOCK.sub(replace, text)
    for name, body in blocks.items():
        if name not in found:
            heading = f'## `{name[len("usage "):]}`' if name.startswith('usage ') else ''
            text = text.rstrip('\n') + '\n\n' + (heading + '\n\n' if heading else '')
            text += _block(name, body)
    return text


def stale_pages(root: Optional[pathlib.Path] = None,
                blocks: Optional[Callable[[], dict[str, dict[str, str]]]] = None,
                write: bool = False) -> list[str]:
    """Pages under ``root`` (default: this repository) whose generated blocks differ from the
    code, rewritten when ``write``; ``blocks`` replaces :func:`generated_blocks`."""
    root = ROOT if root is None else root
    stale = []
    for page, page_blocks in (blocks or generated_blocks)().items():
        path = root / page
        text = path.read_text(encoding='utf-8') if path.exists() else ''
        new = render(text, page_blocks)
        if new != text:
            stale.append(page)
            if write:
                path.write_text(new, encoding='utf-8')
    return stale


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n', 1)[0])
    parser.add_argument('--check', action='store_true',
                        help='Change nothing; exit 1 when a generated block is stale.')
    args = parser.parse_args(argv)
    stale = stale_pages(write=not args.check)
    if args.check and stale:
        pages = ' and '.join(stale)
        print(f"{pages} {'is' if len(stale) == 1 else 'are'} stale: the generated blocks "
              'differ from the code; run python tools/docs.py to rewrite them.',
              file=sys.stderr)
        return 1
    for page in stale:
        print(f'rewrote the generated blocks of {page}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
