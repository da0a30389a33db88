"""The one error of the library layer: a file or field that cannot be used."""


class LibraryError(ValueError):
    """A library file that is missing, malformed or unsafe; names the file and the field."""

    def __init__(self, path, field, message):
        self.path = str(path)
        self.field = field
        self.detail = message
        where = f'{self.path} [{field}]' if field else self.path
        super().__init__(f'{where}: {message}')
