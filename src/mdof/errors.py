"""The one error of a model that cannot be used: :class:`ModelError`, saying where the mistake is.

Every engine module raises it (the reader for a mistake in the file, the joints for kinematics
that do not respect them, the routes for joints that do not match the bodies' freedom), and the
command line turns it into exit status 2 with one line.

    >>> str(ModelError("missing the mass", file="a.yaml", entry="bodies.b1", field="mass"))
    "a.yaml: bodies.b1: field 'mass': missing the mass"
"""
from __future__ import annotations


class ModelError(ValueError):
    """A model description that cannot be used, with where the mistake is.

    ``str(error)`` reads ``FILE: ENTRY: field 'FIELD': MESSAGE``.
    """

    def __init__(self, message: str, *, file: str | None = None, entry: str | None = None,
                 field: str | None = None):
        self.file, self.entry, self.field, self.message = file, entry, field, message
        super().__init__(str(self))

    def __str__(self) -> str:
        where = [self.file or "<model>"]
        if self.entry:
            where.append(self.entry)
        if self.field:
            where.append(f"field '{self.field}'")
        return ": ".join(where + [self.message])
