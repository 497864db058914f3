"""``python -m cablerobot`` runs the command-line tool."""

from cablerobot.cli import main

main()
