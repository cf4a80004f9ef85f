"""``python -m huntgather``: the ``huntgather`` command."""

from huntgather.cli import main

main()
