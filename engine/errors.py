"""The one error type the engine raises for bad input: a clear message, exit status 2."""


class KBError(Exception):
    """Bad input in a knowledge file, a descriptor, a query or a command-line option.

    The message already names where the problem is (``file: entry 'x', field 'y': ...`` or
    ``file:line:col: ...``); the CLI prints it and exits with :attr:`exit_code`.
    """

    exit_code = 2

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message

    def __str__(self) -> str:
        return self.message
