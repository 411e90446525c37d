"""The one exception the core raises on purpose: bad input from the user."""


class InputError(ValueError):
    """A config, scene, robot, domain or dataset that cannot be used.

    The message names the culprit (the config key, the file, the row); the CLI
    prints it and exits with :attr:`tampkit.results.ExitCode.BAD_INPUT`.
    """
