"""MkDocs hooks: the pages may show the committed benchmark results (bench/README.md and everything
under bench/results/) as if they lay in the docs folder, and the CLI reference page is generated from
the argparse parser itself, so it cannot drift from `nauscat COMMAND --help`."""
from __future__ import annotations

import os
from pathlib import Path

from mkdocs.structure.files import File

REPO = Path(__file__).resolve().parents[2]
SHOWN = ("bench/results", "bench/README.md")
MARKER = "<!-- cli-reference -->"


def on_files(files, config):
    for entry in SHOWN:
        path = REPO / entry
        found = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for item in found:
            rel = item.relative_to(REPO).as_posix()
            if files.get_file_from_path(rel) is None:
                files.append(File(rel, str(REPO), config["site_dir"], config["use_directory_urls"]))
    return files


def cli_reference() -> str:
    """Every subcommand's --help, as argparse prints it, at a fixed width."""
    os.environ["COLUMNS"] = "100"
    from nauscat.cli.parser import build_parser

    parser = build_parser()
    parts = ["## `nauscat`", "", "```text", parser.format_help().rstrip(), "```", ""]
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, command in sub.choices.items():
        parts += [f"## `nauscat {name}`", "", "```text", command.format_help().rstrip(), "```", ""]
    return "\n".join(parts)


def on_page_markdown(markdown, page, config, files):
    if MARKER in markdown:
        return markdown.replace(MARKER, cli_reference())
    return markdown
