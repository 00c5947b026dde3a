"""Command-line interface: the `jumpgen` command."""
