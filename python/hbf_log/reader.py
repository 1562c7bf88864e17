"""Decoded events of an hbf LCM log."""

import collections

from .log_file import LogFormatError, read_raw
from .message_types import load_types

LogEvent = collections.namedtuple(
    "LogEvent", ["channel", "timestamp_us", "message", "offset"])
LogEvent.__doc__ = """One decoded event: channel, timestamp (µs since the
epoch, when the logger received it), message (the generated class's object,
None for a type hbf does not know) and its byte offset in the file."""


def read(path, types=None, allow_cut=False, channels=None):
    """Yields a LogEvent for every event of the LCM log at `path`.

    `types`: a MessageTypes (default: load_types()). `allow_cut`: end
    quietly at an event cut off by the end of the file (a log whose logger
    died) instead of raising. `channels`: if given, a container of channel
    names; other events are skipped undecoded. Raises LogFormatError naming
    the file and the offset for a corrupt or truncated log and for a
    payload of a known type that does not decode."""
    types = types or load_types()
    for raw in read_raw(path, allow_cut=allow_cut):
        if channels is not None and raw.channel not in channels:
            continue
        try:
            message = types.decode(raw.data)
        except ValueError as e:
            raise LogFormatError("%s: event %d at offset %d on %s: %s"
                                 % (path, raw.event_number, raw.offset,
                                    raw.channel, e)) from None
        yield LogEvent(raw.channel, raw.timestamp_us, message, raw.offset)


def count_channels(path, allow_cut=False):
    """The number of events per channel of the log at `path` (a dict),
    without decoding them."""
    counts = collections.Counter()
    for raw in read_raw(path, allow_cut=allow_cut):
        counts[raw.channel] += 1
    return dict(counts)
