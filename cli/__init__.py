"""The ``swarmbt`` command line: a typer app whose commands are thin wrappers over one library call.

This package is the only place in swarmbt that prints. Each command group lives in its own module
(``run``, ``scenario``, ``behaviors``, ...); :mod:`swarmbt.cli.app` registers them and maps errors
to exit codes: 0 success, 2 bad input, 1 anything else.

To add a command: write ``cli/<group>.py`` with a function whose parameters use the shared
``Annotated`` aliases of :mod:`swarmbt.cli.options` and whose docstring (with an ``Example:``) is its
``--help``; have it call one library function and print through :mod:`swarmbt.cli.output`; then
import the module in :mod:`swarmbt.cli.app` and add one ``app.command("name")(group.function)`` line.
Errors need no handling in the command: raise, and the app maps the exception to a message and an
exit code.
"""
