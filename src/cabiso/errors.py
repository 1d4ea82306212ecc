"""The one exception type that means "the user's input is wrong".

Every reader, validator and command raises :class:`InputError` with a message that
names the file, line or key and what is wrong. The CLI turns it into one line on
stderr and exit status 2; nothing else is caught there, so a bug still shows its
traceback.
"""


class InputError(ValueError):
    """Bad user input: a file, a line, a key or a value that cannot be used."""
