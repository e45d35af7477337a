"""vic.Error and vic.Status: how a failing call into libvic reaches Python."""
from __future__ import annotations

import enum


class Status(enum.IntEnum):
    """libvic's vic_status values (vic.h; pinned, appended only)."""

    OK = 0
    INVALID_ARGUMENT = 1
    BAD_INPUT = 2
    IO = 3
    NOT_OBSERVABLE = 4
    DIVERGED = 5
    NOT_IMPLEMENTED = 6
    OUT_OF_MEMORY = 7
    INTERNAL = 8


class Error(Exception):
    """A failed vic call: `status` (a Status) and libvic's one-line `message`.

    Bad input carries "FILE:LINE: reason" in its message, as the CLI prints it.
    """

    def __init__(self, status: int, message: str) -> None:
        super().__init__(int(status), message)
        try:
            self.status: Status | int = Status(status)
        except ValueError:  # a status of a newer libvic than this package knows
            self.status = int(status)
        self.message = message

    def __str__(self) -> str:
        return self.message
