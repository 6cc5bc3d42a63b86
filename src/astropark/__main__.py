"""``python -m astropark`` runs the command line."""

from .cli import main

main()
