"""Subcommands of ``ship-sim``: each module defines add_arguments(parser) and run(args, config)."""
