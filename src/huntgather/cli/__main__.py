"""``python -m huntgather.cli``."""

from huntgather.cli import main

main()
