"""Every command's --help as the README's command reference shows it (cog writes it there)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import cast

import click

from teamsynth.cli import main
from teamsynth.cli.options import MEMORY_HERE


def command_paths(group: click.Group = main) -> list[tuple[str, ...]]:
    """Every command and subcommand, as the words after `teamsynth`, in help order."""
    paths: list[tuple[str, ...]] = []
    for name in group.list_commands(click.Context(group)):
        command = group.commands[name]
        paths.append((name,))
        if isinstance(command, click.Group):
            paths += [(name, *sub) for sub in command_paths(command)]
    return paths


def help_pages(width: int = 88) -> list[tuple[str, str]]:
    """(`teamsynth COMMAND`, its --help) for the group and every command, at a fixed width
    and without this machine's memory figure: the README's command reference, the same
    text on every machine."""
    pages = []
    with _without_machine_figures():
        for path in [(), *command_paths()]:
            ctx = click.Context(
                main,
                info_name="teamsynth",
                terminal_width=width,
                max_content_width=width,
                **main.context_settings,
            )
            command: click.Command = main
            for word in path:  # every word but the last names a group (command_paths)
                command = cast(click.Group, command).commands[word]
                ctx = click.Context(command, info_name=word, parent=ctx)
            pages.append((" ".join(("teamsynth", *path)), command.get_help(ctx)))
    return pages


@contextmanager
def _without_machine_figures() -> Iterator[None]:
    """--memory-limit's help without this machine's default while the block formats help
    (taken out before wrapping, since its digits move every line break after it)."""
    options = [
        o
        for command in main.commands.values()  # the top-level commands hold the option
        for o in command.params
        if isinstance(o, click.Option) and o.name == "memory_limit"
    ]
    saved = [o.help for o in options]
    for o in options:
        o.help = (o.help or "").replace(MEMORY_HERE, "")
    try:
        yield
    finally:
        for o, text in zip(options, saved, strict=True):
            o.help = text
