"""``python -m vmgrasp``: the command line, as the ``vmgrasp`` script runs it."""

from vmgrasp.cli.app import main

main()
